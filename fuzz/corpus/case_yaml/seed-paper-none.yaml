# The paper's condition 1: no wheel–rail excitation (perfect wheels on a perfect, straight
# track) at 250 km/h. The roller loads then vary only with the cage: each roller is loaded as it
# passes the top of the bearing (the load zone) once per cage revolution.
name: paper-none
description: Full vehicle at 250 km/h on straight CRTS II slab track without excitation (paper condition 1).
model: vehicle
vehicle: crh-paper
track: crts2-slab
bearing: tbu-130x240x160
speed_kmh: 250
duration_s: 3.5
settle_s: 0.5
output:
  rate_hz: 5000
  channels:
    - axlebox1_left_row1_max_outer_load_n
    - axlebox1_left_row2_max_outer_load_n
    - axlebox1_left_row1_roller0_outer_load_n
    - axlebox1_left_radial_force_n
    - axlebox1_left_axial_force_n
    - axlebox1_left_box_lateral_acceleration_m_s2
