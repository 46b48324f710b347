# The paper's field test (Sect. 2.2, Fig. 4): a bogie with a 19th-order polygonal wheel at
# 245 km/h; the lateral acceleration of "the axle box near the polygonal wheel" shows the
# polygon's passing frequency 19·V/(2πR) = 447.5 Hz. The paper gives neither the amplitude nor
# the line. DEFAULT: one polygonal wheel (left wheel of the leading wheelset, next to the
# sensor box axlebox1_left) of 0.02 mm (measured 19th-order amplitudes on CRH wheels are
# 0.01–0.05 mm), on the Chinese ballastless-track spectrum. A polygon in phase on both wheels
# of a wheelset would push the wheelset laterally by N sin δ equally and oppositely on the two
# wheels, and its lateral line would cancel.
name: field-test-19th-245
description: Field test of the paper, 245 km/h, 19th-order polygon on the leading wheelset, cn-hsr-ballastless irregularity.
model: vehicle
vehicle: crh-paper
track: crts2-slab
bearing: tbu-130x240x160
speed_kmh: 245
duration_s: 2.5
settle_s: 0.5
excitation:
  wheel_polygon:
    - {order: 19, amplitude_mm: 0.02, phase_deg: 0}
  polygon_wheelsets: [1]
  polygon_side: left
  # TB/T 3352 ends at 2 m wavelength (35 Hz at 250 km/h); below it, short-wave rail roughness
  # at the ISO 3095:2013 limit level (a smooth, ground rail; bridged log–log to the spectrum at
  # 2 m), independent on the two rails, down to 0.04 m.
  track_irregularity:
    spectrum: cn-hsr-ballastless
    rail_roughness: {offset_db: 0}
output:
  rate_hz: 5000
  channels:
    - axlebox1_left_box_lateral_acceleration_m_s2
    - axlebox1_left_box_vertical_acceleration_m_s2
    - axlebox1_left_row1_max_outer_load_n
