# A wheelset with its sprung mass runs at 200 km/h over a dipped rail joint on both rails of
# CRTS II slab track: the classic P1 (high-frequency, rail mass on the contact spring) and
# P2 (30–100 Hz, unsprung mass on the track) force peaks (Jenkins et al. 1974).
name: wheelset-dipped-joint
description: Wheelset with sprung mass at 200 km/h over a 4 mrad dipped joint on slab track.
model: wheelset
vehicle: crh-paper
track: crts2-slab
speed_kmh: 200
duration_s: 0.35
settle_s: 0.15
# The joint's centre is 15 m ahead of the wheelset's start: reached after 0.27 s at 200 km/h,
# when the start transient (sudden start at full speed) has died down.
start_m: 0
excitation:
  dipped_joints:
    # Total dip angle 2α = 4 mrad over 1 m (each side slopes 2 mrad, 1 mm deep), both rails.
    - {shape: vee, position_m: 15.0, length_m: 1.0, total_angle_mrad: 4, rail: both}
output:
  rate_hz: 20000
  channels: [wheel_rail_force_left_n, wheel_rail_force_right_n, wheelset_position_m]
