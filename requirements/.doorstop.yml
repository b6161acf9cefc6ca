settings:
  digits: 3
  itemformat: yaml
  prefix: OISI
  sep: '-'
attributes:
  publish:
  - title
  - verification
  - criterion
