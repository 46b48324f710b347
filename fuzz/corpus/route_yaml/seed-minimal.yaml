name: r
vehicle: crh-paper
bearing: tbu-130x240x160
track: crts2-slab
service: {annual_km: 500000, design_life_years: 5}
lubrication: {kappa: 2, ec: 0.5}
load_states:
  - {name: full, payload_kg: 6800, share: 1}
wheels:
  reprofiling_interval_km: 50000
  polygon_grid_km: 25000
  polygon:
    - {order: 20, phase_deg: 0, km: [0, 50000], amplitude_mm: [0.003, 0.01]}
  flats:
    - {wheelset: 1, side: left, shape: fresh, length_mm: 20}
simulation: {window_s: 0.5, settle_s: 0.2, output_rate_hz: 2000, seeds_per_condition: 2}
segments:
  - name: a
    length_km: 10
    speed_kmh: 300
    curve_radius_m: 7000
    cant_mm: 100
    irregularity: {spectrum: cn-hsr-ballastless, scale: 1.0}
    defects:
      dipped_joints_per_km: 0.5
      joint: {shape: cosine, length_m: 1.0, total_angle_mrad: 2.0, rail: both}
