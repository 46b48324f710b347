# The paper's condition 3: track irregularity only. The paper drives its model with a measured
# Chinese high-speed line; we use the Chinese ballastless-track spectrum (cn-hsr-ballastless,
# TB/T 3352) sampled with the case seed, all four components (vertical, alignment, cross level,
# gauge).
name: paper-track
description: Full vehicle at 250 km/h on straight slab track with cn-hsr-ballastless irregularity and ISO 3095-limit rail roughness, round wheels (paper condition 3).
model: vehicle
vehicle: crh-paper
track: crts2-slab
bearing: tbu-130x240x160
speed_kmh: 250
duration_s: 3.5
settle_s: 0.5
excitation:
  # TB/T 3352 ends at 2 m wavelength (35 Hz at 250 km/h); below it, short-wave rail roughness
  # at the ISO 3095:2013 limit level (a smooth, ground rail; bridged log–log to the spectrum at
  # 2 m), independent on the two rails, down to 0.04 m.
  track_irregularity:
    spectrum: cn-hsr-ballastless
    rail_roughness: {offset_db: 0}
output:
  rate_hz: 5000
  channels:
    - axlebox1_left_row1_max_outer_load_n
    - axlebox1_left_row2_max_outer_load_n
    - axlebox1_left_row1_roller0_outer_load_n
    - axlebox1_left_radial_force_n
    - axlebox1_left_axial_force_n
    - axlebox1_left_box_lateral_acceleration_m_s2
