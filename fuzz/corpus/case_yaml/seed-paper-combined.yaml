# The paper's condition 4 (comprehensive excitation): the 20th-order polygon of condition 2 and
# the track irregularity of condition 3 together.
name: paper-combined
description: Full vehicle at 250 km/h, 20th-order 0.01 mm polygon on every wheel and cn-hsr-ballastless irregularity (paper condition 4).
model: vehicle
vehicle: crh-paper
track: crts2-slab
bearing: tbu-130x240x160
speed_kmh: 250
duration_s: 3.5
settle_s: 0.5
excitation:
  wheel_polygon:
    - {order: 20, amplitude_mm: 0.01, phase_deg: 0}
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
