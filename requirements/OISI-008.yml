active: true
derived: false
header: ''
level: 4.1
links: []
normative: true
ref: ''
reviewed: null
title: Lock sequence completes
text: >-
  On a lock command the locking module shall run through extraction, maintenance and
  contraction and hold the interfaces with at least 90 % of the 200 N design preload.
rationale: >-
  Paper Sec. III-A, Fig. 3(b): cylindrical cam, three phases. The cam profile, motor and
  preload are our reconstruction (the paper gives no figures).
verification:
  method: test
  scenario: interface_lock.yml
criterion: {metric: lock_sequence_ok, comparator: '>=', threshold: 1, unit: '1', quantifier: value}
