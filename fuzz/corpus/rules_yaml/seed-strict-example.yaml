# An EXAMPLE of a failing check: limits far stricter than any real high-speed criterion, so that
# a route which passes multiple-unit-guideline.yaml fails here and shows what a failure looks
# like (exit 1, the failing rules listed with their source, JUnit failures). Not for use.
#
#   axlelife check --rules strict-example report.json     # exit 1
version: 1
name: strict-example
description: >-
  Deliberately strict example rules that a normal route fails; shows failures and warnings.
rules:
  - id: l10-billion-km
    description: Every bearing lasts a billion km (about 2000 years of service).
    metric: l10_km
    scope: each_bearing
    min: 1.0e9
    source: example only (not a real criterion, not from a standard)

  - id: stress-below-static-running
    description: The peak contact stress stays below 600 MPa.
    metric: peak_contact_stress_mpa
    scope: worst_row
    max: 600
    source: >-
      example only (not a real criterion, not from a standard): the static peak roller load
      alone gives about 700 MPa at the inner raceway of tbu-130x240x160

  - id: no-cycles-above-8kn
    description: No more than 10 roller load cycles per 1000 km reach 8 kN.
    metric: exceedance_cycles
    level_kn: 8
    per: 1000_km
    scope: each_row
    max: 10
    source: example only (not a real criterion, not from a standard)

  - id: static-safety-50
    description: Static safety of at least 50 (shown as a warning).
    metric: static_safety_s0
    scope: worst_bearing
    min: 50
    severity: warning
    source: example only (not a real criterion, not from a standard)
