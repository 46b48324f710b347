# A small route for the Python package's tests and docs/python.md: one 10 km segment at
# 250 km/h, 0.2 s windows (as the Rust end-to-end tests' SmallRoute), and an uncertainty block
# over the polygon growth (for `axlelife.uncertainty`).
name: small
vehicle: crh-paper
bearing: tbu-130x240x160
track: crts2-slab
seed: 7
service: {annual_km: 400000, design_life_km: 2000000}
load_states:
  - {name: full, payload_kg: 6000, share: 1}
wheels:
  reprofiling_interval_km: 100000
  polygon_grid_km: 100000
  polygon:
    - {order: 20, km: [0, 100000], amplitude_mm: [0.005, 0.08]}
simulation: {window_s: 0.2, settle_s: 0.15, output_rate_hz: 4000}
segments:
  - name: line
    length_km: 10
    speed_kmh: 250
    irregularity: {spectrum: cn-hsr-ballastless, scale: 1}
uncertainty:
  inputs:
    - {path: wheels.polygon_scale, distribution: lognormal, median: 1.0, sigma: 0.3}
