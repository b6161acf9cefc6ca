active: true
derived: false
header: ''
level: 3.5
links: []
normative: true
ref: ''
reviewed: null
title: Active interface height within Table II
text: The active interface shall be at most 86 mm high.
rationale: Paper Table II.
verification:
  method: inspection
  scenario: interface_design.yml
criterion: {metric: height_mm, comparator: '<=', threshold: 86, unit: mm, quantifier: value}
