# The paper's condition 2: wheel polygon only. Every wheel has a 20th-order polygon of
# 0.01 mm radius amplitude, with no phase difference between the two wheels of a wheelset; the
# passing frequency at 250 km/h is 20·V/(2πR) = 480.5 Hz.
name: paper-polygon
description: Full vehicle at 250 km/h, every wheel a 20th-order polygon of 0.01 mm, perfect straight slab track (paper condition 2).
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
output:
  rate_hz: 5000
  channels:
    - axlebox1_left_row1_max_outer_load_n
    - axlebox1_left_row2_max_outer_load_n
    - axlebox1_left_row1_roller0_outer_load_n
    - axlebox1_left_radial_force_n
    - axlebox1_left_axial_force_n
    - axlebox1_left_box_lateral_acceleration_m_s2
