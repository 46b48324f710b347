# Example rule set for `plan --from-measured` (docs/measured-wheels-and-baselines.md): the shipped
# reprofiling-planning criteria that limit on the reference route in this model revision are
# none, so this set makes the wheel-contact criterion an error at 5 % of the running.
version: 1
name: reprofiling-contact-loss
description: >-
  Reprofile before a wheel is off the rail for more than 5 % of the running (guideline), and keep
  the polygon-driven contact stress below the fatigue-limit stress.
rules:
  - id: wheels-on-the-rail-5pct
    description: A wheel is off the rail for at most 5 % of the running.
    metric: wheel_contact_loss_pct
    scope: route
    max: 5
    source: "guideline (not from a standard): example threshold for the worked example"
  - id: polygon-fatigue-stress
    description: The peak contact stress stays below the ≈ 1500 MPa fatigue-limit stress.
    metric: peak_contact_stress_mpa
    scope: each_bearing
    max: 1500
    source: "guideline (not from a standard): as rules/reprofiling-planning.yaml"
