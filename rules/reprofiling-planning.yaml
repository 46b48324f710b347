# Acceptance criteria for choosing the wheel reprofiling interval (`axlelife plan`) of a
# high-speed EMU with the shipped bearing tbu-130x240x160. The life and static rules are those of
# multiple-unit-guideline; what makes this a planning rule set is that the growth of the wheel
# polygon must not drive the roller–raceway contact stress above the fatigue-limit stress: that
# rule is an error here (a warning in the guideline), so it limits the interval.
#
#   axlelife plan profiles/routes/reference-hsr.yaml --rules reprofiling-planning
version: 1
name: reprofiling-planning
description: >-
  Reprofiling-interval criteria: bearing life and static capacity as the multiple-unit guideline,
  and no polygon-driven contact stress above the fatigue-limit stress.
defaults:
  severity: error
rules:
  - id: l10-design-life
    description: Every bearing's basic rating life covers the bearing design life.
    metric: l10_km
    scope: each_bearing
    min: 2400000
    source: >-
      guideline (not from a standard): as multiple-unit-guideline (2.4 million km overhaul life of
      CRH-type EMU axle-box bearings).

  - id: lnm95-bogie-overhaul
    description: At 95 % reliability the worst bearing reaches the 1.2 million km bogie overhaul.
    metric: lnm_km
    reliability_pct: 95
    scope: worst_bearing
    min: 1200000
    severity: warning
    source: >-
      guideline (not from a standard): as multiple-unit-guideline; its 95 % reliability also sets
      the plan's bearing replacement / inspection point (L_nm at 95 %).

  - id: iso76-static-stress
    description: The peak roller–raceway contact stress stays below the static load rating stress.
    metric: peak_contact_stress_mpa
    scope: each_row
    max: 4000
    source: ISO 76:2006, basic static load rating, 4000 MPa for roller bearings.

  - id: static-safety
    description: Static safety S0 = C0/P0,max of the worst bearing is at least 3.
    metric: static_safety_s0
    scope: worst_bearing
    min: 3
    source: >-
      guideline (not from a standard): bearing makers' catalogue value for rotating roller
      bearings under pronounced shock loads (s0 ≥ 3).

  - id: polygon-fatigue-stress
    description: >-
      The polygon-driven peak contact stress stays below the stress behind the fatigue load limit
      over the whole reprofiling cycle.
    metric: peak_contact_stress_mpa
    scope: worst_row
    max: 1500
    source: >-
      guideline (not from a standard): about 1500 MPa, the contact stress at which ISO 281:2007
      defines the fatigue load limit C_u (value not checked against the standard's text); the
      wheels are to be reprofiled before the polygon raises the peak roller loads into the range
      that consumes raceway life.

  - id: peak-roller-load
    description: The peak roller–outer-raceway load stays below 4 × the static peak roller load.
    metric: peak_outer_contact_load_kn
    scope: worst_bearing
    max: 30
    severity: warning
    source: >-
      guideline (not from a standard): as multiple-unit-guideline (about 4 × the 7.26 kN static
      peak roller load of Liao et al.).

  - id: wheels-on-the-rail
    description: >-
      A wheel is off the rail for at most 1 % of the running (distance-weighted over the
      conditions): beyond it the bearing loads are landing impacts, outside what the model was
      checked against.
    metric: wheel_contact_loss_pct
    scope: route
    max: 1
    severity: warning
    source: >-
      guideline (not from a standard): a warning only, until limits from the vehicle-dynamics
      acceptance standards (wheel unloading of GB/T 5599-2019 / EN 14363) are adopted by the
      operator; see the README, "Validity of the polygon results".
