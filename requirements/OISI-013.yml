active: true
derived: false
header: ''
level: 3.4
links: []
normative: true
ref: ''
reviewed: null
title: Lightweight interface mass within Table II
text: The lightweight interface shall have a mass of at most 0.08 kg.
rationale: Paper Table II.
verification:
  method: inspection
  scenario: interface_design.yml
criterion: {metric: m_lightweight_kg, comparator: '<=', threshold: 0.08, unit: kg, quantifier: value}
