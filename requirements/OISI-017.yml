active: true
derived: true
header: ''
level: 2.4
links: [OISI-006]
normative: true
ref: ''
reviewed: null
title: Compliant loop phase margin
text: >-
  The compliant docking loop along Z shall keep a phase margin of at least 45 deg at every
  contact stiffness from 1e3 to 1e9 N/m.
rationale: Derived, as OISI-016; 45 deg is the usual design rule for a phase margin.
verification:
  method: analysis
  scenario: control_loop_margins.yml
criterion: {metric: phase_margin_deg, comparator: '>=', threshold: 45, unit: deg, quantifier: value}
