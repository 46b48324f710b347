# Acceptance criteria for the axle-box bearings of a high-speed multiple unit (EMU, CRH class),
# sized for the shipped bearing tbu-130x240x160 (C = 934.7 kN computed from the geometry,
# C0 ≈ 1.6 MN). Each rule says where its limit comes from. Values taken from a standard say which;
# every other value is marked "guideline (not from a standard)" with its reasoning, and is to be
# replaced by the operator's or bearing supplier's agreed figure.
#
#   axlelife check --rules multiple-unit-guideline report.json
version: 1
name: multiple-unit-guideline
description: >-
  Life and contact-stress criteria for the axle-box bearings of a high-speed EMU (CRH class,
  2.4 million km bearing design life, wheels reprofiled every ~200 000 km).
defaults:
  severity: error
rules:
  - id: l10-design-life
    description: Every bearing's basic rating life covers the bearing design life.
    metric: l10_km
    scope: each_bearing
    min: 2400000
    source: >-
      guideline (not from a standard): L10 at least the 2.4 million km design life of a CRH-type
      EMU axle-box bearing (operators renew axle-box bearings at the 2.4 million km overhaul);
      EN 12080 and EN 12082 set bearing quality and rig-test requirements but no rating life.

  - id: lnm95-bogie-overhaul
    description: At 95 % reliability the worst bearing reaches the 1.2 million km bogie overhaul.
    metric: lnm_km
    reliability_pct: 95
    scope: worst_bearing
    min: 1200000
    severity: warning
    source: >-
      guideline (not from a standard): 1.2 million km, the bogie overhaul interval of CRH-type
      EMUs; a1(95 %) = 0.64 (ISO 281:2007).

  - id: damage-per-reprofiling
    description: No wheel reprofiling cycle uses more than 10 % of a bearing's L10.
    metric: damage_per_reprofiling_cycle
    scope: worst_bearing
    max: 0.10
    severity: warning
    source: >-
      guideline (not from a standard): keeps the polygon-driven damage of one reprofiling interval
      small against the life; with a 200 000 km interval it corresponds to L10 ≥ 2 million km.

  - id: iso76-static-stress
    description: The peak roller–raceway contact stress stays below the static load rating stress.
    metric: peak_contact_stress_mpa
    scope: each_row
    max: 4000
    source: >-
      ISO 76:2006, basic static load rating: 4000 MPa at the centre of the most heavily loaded
      roller–raceway contact of roller bearings (total permanent deformation ≈ 0.0001 of the
      roller diameter). A peak above it means the bearing sees more than C0.

  - id: static-safety
    description: Static safety S0 = C0/P0,max of the worst bearing is at least 3.
    metric: static_safety_s0
    scope: worst_bearing
    min: 3
    source: >-
      guideline (not from a standard): bearing makers' catalogue value for rotating roller
      bearings under pronounced shock loads with normal running requirements (s0 ≥ 3, e.g. the
      Schaeffler/FAG guideline table); ISO 76:2006 defines S0 = C0/P0.

  - id: fatigue-limit-stress
    description: The peak contact stress stays below the stress behind the fatigue load limit.
    metric: peak_contact_stress_mpa
    scope: worst_row
    max: 1500
    severity: warning
    source: >-
      guideline (not from a standard): about 1500 MPa, the contact stress at which ISO 281:2007
      defines the fatigue load limit C_u (value not checked against the standard's text); loads
      above it are the ones that consume life.

  - id: p-over-c
    description: The dynamic equivalent load of the worst bearing is at most 10 % of C.
    metric: p_eq_kn
    scope: worst_bearing
    max: 93.5
    severity: warning
    source: >-
      guideline (not from a standard): catalogue rule of thumb P/C ≤ 0.1 for long-life roller
      bearings, with C = 934.7 kN computed for tbu-130x240x160.

  - id: peak-roller-load
    description: The peak roller–outer-raceway load stays below 4 × the static peak roller load.
    metric: peak_outer_contact_load_kn
    scope: worst_bearing
    max: 30
    severity: warning
    source: >-
      guideline (not from a standard): about 4 × the 7.26 kN static peak roller load and 3 × the
      ≈ 10 kN peak under combined track irregularity and polygon excitation reported by Liao et
      al. for this bearing; flags impacts (dipped welds, flats) well beyond normal running.

  - id: impact-exceedances
    description: Only a small share of the roller load cycles reach 10 kN over the design life.
    metric: exceedance_cycles
    level_kn: 10
    per: design_life
    scope: worst_row
    max: 1.0e9
    severity: warning
    source: >-
      guideline (not from a standard): placeholder to calibrate against measured axle-box loads;
      10 kN is about 1.4 × the paper's 7.26 kN static peak roller load, 1e9 cycles about 15 % of
      the ≈ 6e9 load-zone passes of a row's 17 rollers over 2.4 million km.
