# Ballasted track with CHN60 rail and concrete sleepers: Zhai, Wang & Lin (2004), "Modelling and
# experiment of railway ballast vibrations", J. Sound Vib. 270 (docs/references.md §8).
# Support values are per rail seat (per support per rail).
name: ballasted-zhai2004
description: Ballasted track, CHN60 rail, concrete sleepers at 0.60 m (Zhai et al. 2004).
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
  polar_inertia_kg_m2_per_m: 0.2937
  foot_width_m: 0.150              # CHN60 section (TB/T 2344)
  # UNVERIFIED section geometry for the rail's lateral/torsional model: CHN60 is 176 mm high and
  # its shear centre lies low in the web, near the wide foot (the foot dominates the lateral
  # bending inertia); 45 mm above the foot base is the estimate used here, so the head's contact
  # point is 131 mm above it and the foot's fastener line 45 mm below it.
  head_above_shear_centre_m: 0.131
  foot_below_shear_centre_m: 0.045
fastener:
  spacing_m: 0.60
  vertical: {stiffness_n_per_m: 6.5e7, damping_n_s_per_m: 7.5e4}
  # UNVERIFIED: lateral pad values not found in a public source (see crts2-slab.yaml).
  lateral: {stiffness_n_per_m: 3.0e7, damping_n_s_per_m: 5.0e4}
foundation:
  type: ballasted
  sleeper_mass_per_rail_kg: 125.5     # 251 kg sleeper, half per rail
  ballast_mass_kg: 531.4
  ballast: {stiffness_n_per_m: 1.3775e8, damping_n_s_per_m: 5.88e4}
  subgrade: {stiffness_n_per_m: 7.75e7, damping_n_s_per_m: 3.115e4}
