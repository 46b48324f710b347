# Reference high-speed route (a design of this project, not a real line): 555 km of ballastless
# slab track run at 250–350 km/h, with large-radius curves, a welded city section with dipped
# welds, older track with a larger irregularity, the Chinese TB/T 3352-2014 spectrum throughout
# with short-wave rail roughness at the ISO 3095:2013 limit level below its 2 m shortest
# wavelength (as the paper-comparison track cases: the spectrum alone stops at ≈ 35–50 Hz),
# and wheels reprofiled every 200 000 km. `axlelife run profiles/routes/reference-hsr.yaml`.
name: reference-hsr
description: >-
  Reference 555 km high-speed line, 250–350 km/h, CRTS II slab track, TB/T 3352 irregularity,
  paper vehicle and bearing, 200 000 km reprofiling interval.
vehicle: crh-paper
bearing: tbu-130x240x160
track: crts2-slab
seed: 2026
service:
  # DEFAULT: CRH-type EMUs run 400 000–600 000 km a year.
  annual_km: 500000
  # DEFAULT: the level-5 overhaul of CRH axle-box bearings is at 2.4 million km.
  design_life_km: 2400000
reliability_pct: 90
load_states:
  # DEFAULT: 8-car EMU trailer car, ~85 seats at 80 kg with luggage = 6.8 t fully booked.
  - {name: full, payload_kg: 6800, share: 0.6}
  - {name: half, payload_kg: 3400, share: 0.4}
wheels:
  reprofiling_interval_km: 200000
  # Common grid of polygon mileage (km since reprofiling); 200 000 km → 9 states.
  polygon_grid_km: 25000
  polygon:
    # The shipped default growth (excitation::polygon::DEFAULT_GROWTH_KM_MM) of the dominant
    # 20th order, and a weaker 24th order at half of it: an assumption, not fitted data.
    - {order: 20, phase_deg: 0, km: [0, 50000, 100000, 150000, 200000], amplitude_mm: [0.003, 0.010, 0.030, 0.060, 0.080]}
    - {order: 24, phase_deg: 40, km: [0, 50000, 100000, 150000, 200000], amplitude_mm: [0.0015, 0.005, 0.015, 0.030, 0.040]}
simulation:
  # Two irregularity samples per condition, each 0.5 s evaluated after 0.1 s of settling,
  # observers at 4 kHz (every ~6th step). The start transient is over within 0.05 s: in
  # 0.05 s blocks from the start, the bearings' damage matches the later blocks to ±1 % on
  # straight and curved track (docs/references.md §32). The two seeds' interval of each
  # bearing's L10 is ±0.06–0.16 %; against one 1 s window after 0.4 s, the lives differ by
  # +0.2 to +1.3 %.
  window_s: 0.5
  settle_s: 0.1
  output_rate_hz: 4000
  seeds_per_condition: 2
segments:
  - name: city-exit
    length_km: 25
    speed_kmh: 250
    curve_radius_m: 5500
    cant_mm: 90
    irregularity: {spectrum: cn-hsr-ballastless, scale: 1.0, rail_roughness: {offset_db: 0}}
    defects:
      # Thermite welds with a small dip, one every 2 km on both rails.
      dipped_joints_per_km: 0.5
      joint: {shape: cosine, length_m: 1.0, total_angle_mrad: 2.0, rail: both}
  - name: plain-north
    length_km: 180
    speed_kmh: 350
    irregularity: {spectrum: cn-hsr-ballastless, scale: 1.0, rail_roughness: {offset_db: 0}}
  - name: river-curve
    length_km: 40
    speed_kmh: 300
    curve_radius_m: 7000
    cant_mm: 140
    irregularity: {spectrum: cn-hsr-ballastless, scale: 1.0, rail_roughness: {offset_db: 0}}
  - name: plain-south
    length_km: 220
    speed_kmh: 350
    irregularity: {spectrum: cn-hsr-ballastless, scale: 1.0, rail_roughness: {offset_db: 0}}
  - name: hill-section
    length_km: 60
    speed_kmh: 300
    curve_radius_m: 9000
    cant_mm: 120
    # Older track, 30 % larger irregularity amplitude.
    irregularity: {spectrum: cn-hsr-ballastless, scale: 1.3, rail_roughness: {offset_db: 0}}
  - name: city-approach
    length_km: 30
    speed_kmh: 250
    irregularity: {spectrum: cn-hsr-ballastless, scale: 1.2, rail_roughness: {offset_db: 0}}
