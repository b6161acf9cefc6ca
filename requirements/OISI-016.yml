active: true
derived: true
header: ''
level: 2.3
links: [OISI-006]
normative: true
ref: ''
reviewed: null
title: Compliant loop gain margin
text: >-
  The compliant docking loop along Z shall keep a gain margin of at least 6 dB at every
  contact stiffness from 1e3 to 1e9 N/m.
rationale: >-
  Derived: eqs (6)-(7) close an integral force loop through the contact; REFERENCES.md
  gives the loop-gain limit. 6 dB is the usual design rule for a gain margin (a factor 2
  on the gain). Verified on the sampled linear model (python-control).
verification:
  method: analysis
  scenario: control_loop_margins.yml
criterion: {metric: gain_margin_db, comparator: '>=', threshold: 6, unit: dB, quantifier: value}
