# CRH-type high-speed EMU trailer car, Table 1 of Liao et al. (the paper this tool starts from).
# Values the paper does not give are marked DEFAULT with their source or reasoning.
# Suspension values are per unit: primary per axle box, secondary per air spring (bogie side).
name: crh-paper
description: >-
  High-speed EMU car from Liao et al., Table 1; geometry and missing suspension elements are
  documented CRH-type defaults.
car_body:
  mass_kg: 33786                                          # Table 1
  inertia_kg_m2: {roll: 109500, pitch: 1655300, yaw: 1562300}   # Table 1, about x/y/z
bogie_frame:
  mass_kg: 2056                                           # Table 1
  inertia_kg_m2: {roll: 1390, pitch: 2590, yaw: 3800}     # Table 1
wheelset:
  mass_kg: 1627                                           # Table 1
  inertia_kg_m2: {roll: 825, pitch: 132, yaw: 830}        # Table 1 (pitch = spin axis)
  wheel_diameter_m: 0.92                                  # Table 1: rolling-circle diameter
  # Rigid wheelsets, as in the paper's (Zhai-type) model. crh-paper-flexible is the same car
  # with elastic axles (bending modes to 2 kHz); see docs/model-and-validation.md for what
  # they change.
axle_box:
  # DERIVED (docs/references.md §26): effective mass of a cast-steel swing-arm box for a
  # 130 x 240 cartridge: housing 55, spring seat 12, covers 6 and bearing cup 15 kg (88 kg that
  # move with the bearing), plus a third of the 15 kg arm, which swings about its node (the
  # vertical motion that loads the rollers). Laterally the whole arm moves (111 kg); one mass is
  # used for all directions. The paper gives none.
  mass_kg: 93
  # DERIVED (§26): about the axle, box with the arm's share (not a coordinate of the model).
  pitch_inertia_kg_m2: 4.8
  # DERIVED (§26): roll about the track axis through the bearing centre (thick ring, seat).
  tilt_inertia_kg_m2: 1.5
  # DERIVED (§26): yaw about the vertical through the bearing centre, with the arm and its node
  # eye 0.48 m away.
  yaw_inertia_kg_m2: 4.0
  # The rotary-arm node's radial (longitudinal) and axial (lateral) stiffness. Huo & Dai (2019)
  # give 11.68 MN/m and 7.40 MN/m in total for a CRH2/380A-size EMU; less the coil spring's
  # 0.92 MN/m shear, the node's lateral share is about 6.5 MN/m (§26). Vertically the arm swings
  # about its node, so the node does not carry vertical load.
  guidance_stiffness_n_per_m: {longitudinal: 1.2e7, lateral: 6.0e6, vertical: 0}
  restraint:
    # DERIVED (§26) from a published CRH6 rotary-arm bogie table: spring seat 0.25 m above the
    # bearing centre, node 0.48 m from it towards the bogie centre and 0.03 m above it.
    spring_seat_height_m: 0.25
    arm_length_m: 0.48
    node_height_m: 0.03
    # ASSUMPTION (§26): conical stiffness of a rubber node; the box's rocking hardly depends on
    # it (the node's lateral stiffness at the arm's lever dominates the yaw restraint).
    node_conical_stiffness_n_m_per_rad: 1.0e4
    # ASSUMPTION (§26): loss factor of a filled natural-rubber node, matched at the box's
    # lateral mode on the node and spring (43 Hz at 93 kg), the motion the node governs.
    node_loss_factor: 0.1
    node_damping_frequency_hz: 45
primary_suspension:
  stiffness_n_per_m: {longitudinal: 919800, lateral: 919800, vertical: 886500}   # Table 1
  damping_n_s_per_m:
    vertical: 10000          # Table 1
    # DEFAULT: the paper gives no horizontal primary damping; rubber joints give a little.
    longitudinal: 0
    lateral: 0
secondary_suspension:
  stiffness_n_per_m: {longitudinal: 12800, lateral: 128000, vertical: 225000}    # Table 1
  damping_n_s_per_m:
    lateral: 15000           # Table 1
    vertical: 10000          # Table 1
    longitudinal: 0          # DEFAULT: none given
  # DEFAULT, calibrated for running stability (docs/references.md §31): one yaw damper per
  # bogie side, 750 kN·s/m, the smallest of 250/500/750/1000 kN·s/m with which this car runs
  # without hunting at 385 km/h (1.1 × the 350 km/h line speed) in 7 s on the TB/T 3352 track.
  # At 250 kN·s/m it hunts from 350 km/h on: a 3.5 Hz bogie limit cycle with 12 kN RMS of
  # track-shift force. The paper gives no yaw damper.
  yaw_damper_n_s_per_m: 750000
  # DEFAULT: CRH-type anti-roll bar, 2.5 MN·m/rad per bogie (not in the paper).
  anti_roll_bar_n_m_per_rad: 2500000
geometry:
  # DEFAULT geometry of a 25 m CRH-type car: bogie centres 17.5 m apart, 2.5 m wheelbase,
  # primary springs 2.0 m and air springs 2.46 m apart laterally, bearing centres 2.0 m apart.
  bogie_centre_distance_m: 17.5
  bogie_wheelbase_m: 2.5
  primary_lateral_span_m: 2.0
  secondary_lateral_span_m: 2.46
  journal_spacing_m: 2.0
  car_body_cg_height_m: 1.6
  bogie_cg_height_m: 0.6
  secondary_height_m: 1.0
wheel_rail:
  # DEFAULT contact geometry: LMA wheel on CHN60 rail.
  contact_spacing_m: 1.493        # nominal contact points of standard gauge
  equivalent_conicity: 0.15       # new LMA/CHN60 at 1435 mm gauge, typical
  tread_contact_angle_deg: 2.86   # tan⁻¹(1/20) tread slope
  flange_clearance_mm: 8          # lateral play to flange contact
  flange_stiffness_n_per_m: 1.5e7 # stiff spring for flange contact (Zhai)
  friction_coefficient: 0.3
  # null: G from Zhai's worn-tread formula at the wheel radius (docs/references.md §8).
  hertz_constant_m_per_n_2_3: null
