# One wheelset with its share of the car body and bogie frame (sprung mass on the primary
# suspension) at 250 km/h on CRTS II slab track, perfect wheel and rail: the only excitation is
# the passage over discrete fasteners (v / spacing = 107 Hz). The reference for the subsystem.
name: wheelset-smooth
description: Wheelset with sprung mass on slab track at 250 km/h, no irregularity.
model: wheelset
vehicle: crh-paper
track: crts2-slab
speed_kmh: 250
duration_s: 0.5
settle_s: 0.05
output:
  rate_hz: 10000
  channels: [wheel_rail_force_left_n, wheel_rail_force_right_n, wheelset_displacement_m, rail_displacement_left_m]
