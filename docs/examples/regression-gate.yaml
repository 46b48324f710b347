# CI regression gate: compare a new route report with a baseline report (the main branch's,
# committed or fetched as an artifact):
#   axlelife check --rules docs/examples/regression-gate.yaml NEW/report.json --baseline BASE/report.json
# See docs/measured-wheels-and-baselines.md.
version: 1
name: regression-gate
description: >-
  A change may not cost any bearing more than 5 % of its L10 against the baseline, nor raise the
  peak contact stress of any row by more than 2 % (a warning).
rules:
  - id: l10-no-regression
    description: No bearing loses more than 5 % of its L10 (raceway method) against the baseline.
    metric: l10_km
    scope: each_bearing
    max_drop_pct_vs_baseline: 5
    source: "guideline (not from a standard): CI regression gate"
  - id: iso281-no-regression
    description: No bearing loses more than 5 % of its ISO 281 L10 against the baseline.
    metric: l10_iso281_km
    scope: each_bearing
    max_drop_pct_vs_baseline: 5
    source: "guideline (not from a standard): CI regression gate"
  - id: stress-no-rise
    description: The peak contact stress of the worst row rises by at most 2 %.
    metric: peak_contact_stress_mpa
    scope: worst_row
    max_rise_pct_vs_baseline: 2
    severity: warning
    source: "guideline (not from a standard): CI regression gate"
