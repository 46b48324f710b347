# CRTS II ballastless slab track with CHN60 rail (docs/references.md §8; Zhai's vehicle–track coupled
# dynamics parameters). Support values are per fastener (per support per rail).
name: crts2-slab
description: CRTS II slab track, CHN60 rail, WJ-8 type fasteners at 0.65 m.
gauge_m: 1.435
rail:
  section: CHN60
  mass_per_m_kg: 60.64
  youngs_modulus_pa: 2.059e11
  poisson_ratio: 0.296
  area_m2: 7.745e-3
  second_moment_vertical_m4: 3.217e-5
  second_moment_lateral_m4: 5.24e-6
  torsion_constant_m4: 2.104e-6
  # ρ (I_vert + I_lat) = 7850 · (3.217e-5 + 5.24e-6) kg·m²/m, the section's polar mass inertia.
  polar_inertia_kg_m2_per_m: 0.2937
  foot_width_m: 0.150              # CHN60 section (TB/T 2344)
  # UNVERIFIED section geometry for the rail's lateral/torsional model: CHN60 is 176 mm high and
  # its shear centre lies low in the web, near the wide foot (the foot dominates the lateral
  # bending inertia); 45 mm above the foot base is the estimate used here, so the head's contact
  # point is 131 mm above it and the foot's fastener line 45 mm below it.
  head_above_shear_centre_m: 0.131
  foot_below_shear_centre_m: 0.045
fastener:
  spacing_m: 0.65
  vertical: {stiffness_n_per_m: 6.0e7, damping_n_s_per_m: 4.77e4}
  # UNVERIFIED: lateral fastener values were not found in a public source; 30 MN/m and
  # 50 kN·s/m sit in the 20–40 MN/m range quoted in the literature (docs/references.md §8).
  lateral: {stiffness_n_per_m: 3.0e7, damping_n_s_per_m: 5.0e4}
foundation:
  type: slab
  # Slab 6.45 x 2.55 x 0.20 m at 2500 kg/m³ = 8224 kg, 10 fastener pairs per slab
  # (6.45 m / 0.65 m) and two rails: 411 kg per support per rail.
  slab_mass_per_support_kg: 411
  ca_mortar: {stiffness_n_per_m: 9.0e8, damping_n_s_per_m: 8.3e4}
  subgrade: {stiffness_n_per_m: 6.0e7, damping_n_s_per_m: 9.0e4}
