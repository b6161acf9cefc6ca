# On-orbit crawling around the module warehouse (paper Sec. IV-C and V-D, Figs. 7 and 13).
# A 24 x 16 planar truss of lightweight interfaces at a 0.5 m pitch (12 m x 8 m); the module
# warehouse is a rounded box (superellipse, eps 0.4) 3.2 m x 2.0 m turned by 20 deg; the
# four-armed robot (paper-like dimensions, docs/crawling.md) crawls from the left edge to
# the right edge. Run: `oisi-verif crawl scenarios/crawl_warehouse.yml [--json] [--plot F.png]`.
# The values equal the defaults of the oisi.crawling.gait unit, so that
# scenarios/crawl_campaign.yml (the co-simulation with a scenario space) varies this crawl.
name: crawl-warehouse
crawl:
  truss: {nx: 24, ny: 16, pitch_m: 0.5}
  robot: {placement: sides}          # paper-like robot: every other field at its default
  envelope: {eps: 0.6}               # a = b fitted to the robot's plan-view footprint
  interface_radius_m: 0.0475         # active interface, 95 mm diameter (Table II)
  obstacles:
    - {name: warehouse, a_m: 1.6, b_m: 1.0, eps: 0.4, x_m: 5.75, y_m: 3.6, yaw_deg: 20}
  start: [2, 7]
  goal: [21, 8]
  gait: {swing_time_s: 1.5, body_time_s: 2.0, lift_m: 0.08, step_s: 0.05}
