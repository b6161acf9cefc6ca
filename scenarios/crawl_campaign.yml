# Crawling co-simulation with a scenario space (issue #9, item 7): the crawl of
# scenarios/crawl_warehouse.yml (whose values are the oisi.crawling.gait defaults) executed by
# the kinematic units, with the warehouse pose and the goal varied.
#   gait (plans at setup, commands the body and the interfaces) -> body -> A, B, C, D
#   (Pinocchio IK per branch) -> monitor (attached branches, joint-limit margin, IK error).
# The run stops when the gait is done (stop_time is only an upper bound).
# Operating envelope (ours; the paper gives none): warehouse centre x 4.5-7.0 m, y 2.8-4.4 m,
# yaw -30..30 deg; goal on the two columns before the right edge, rows 3-12. Over it a passage
# above or below the warehouse exists; with larger yaw and a central y the 8 m truss is walled
# off (see docs/crawling.md).
name: crawl-campaign
parameters:
  warehouse_x_m:     {value: 5.75, unit: m, to: [gait.warehouse.x]}
  warehouse_y_m:     {value: 3.6, unit: m, to: [gait.warehouse.y]}
  warehouse_yaw_deg: {value: 20.0, unit: deg, to: [gait.warehouse.yaw]}
  goal_i:            {value: 21, integer: true, to: [gait.goal.i]}
  goal_j:            {value: 8, integer: true, to: [gait.goal.j]}
space:
  warehouse_x_m:     {range: [4.5, 7.0]}
  warehouse_y_m:     {range: [2.8, 4.4]}
  warehouse_yaw_deg: {range: [-30.0, 30.0]}
  goal_i:            {range: [20, 21], integer: true}
  goal_j:            {range: [3, 12], integer: true}
system:
  step: 0.05
  stop_time: 600.0
  algorithm: gauss-seidel
  units:
    gait:    {type: oisi.crawling.gait}
    body:    {type: oisi.crawling.body}
    A:       {type: oisi.crawling.branch, parameters: {branch: A}}
    B:       {type: oisi.crawling.branch, parameters: {branch: B}}
    C:       {type: oisi.crawling.branch, parameters: {branch: C}}
    D:       {type: oisi.crawling.branch, parameters: {branch: D}}
    monitor: {type: oisi.crawling.monitor}
  connections:
    - {from: gait.body.cmd.x, to: body.cmd.x}
    - {from: gait.body.cmd.y, to: body.cmd.y}
    - {from: gait.body.cmd.yaw, to: body.cmd.yaw}
    # branch A
    - {from: body.pos.x, to: A.body.x}
    - {from: body.pos.y, to: A.body.y}
    - {from: body.yaw, to: A.body.yaw}
    - {from: gait.A.target.x, to: A.target.x}
    - {from: gait.A.target.y, to: A.target.y}
    - {from: gait.A.target.z, to: A.target.z}
    - {from: gait.A.target.yaw, to: A.target.yaw}
    - {from: gait.A.stance, to: A.stance}
    - {from: A.attached, to: monitor.A.attached}
    - {from: A.limit_margin, to: monitor.A.limit_margin}
    - {from: A.ik_error, to: monitor.A.ik_error}
    # branch B
    - {from: body.pos.x, to: B.body.x}
    - {from: body.pos.y, to: B.body.y}
    - {from: body.yaw, to: B.body.yaw}
    - {from: gait.B.target.x, to: B.target.x}
    - {from: gait.B.target.y, to: B.target.y}
    - {from: gait.B.target.z, to: B.target.z}
    - {from: gait.B.target.yaw, to: B.target.yaw}
    - {from: gait.B.stance, to: B.stance}
    - {from: B.attached, to: monitor.B.attached}
    - {from: B.limit_margin, to: monitor.B.limit_margin}
    - {from: B.ik_error, to: monitor.B.ik_error}
    # branch C
    - {from: body.pos.x, to: C.body.x}
    - {from: body.pos.y, to: C.body.y}
    - {from: body.yaw, to: C.body.yaw}
    - {from: gait.C.target.x, to: C.target.x}
    - {from: gait.C.target.y, to: C.target.y}
    - {from: gait.C.target.z, to: C.target.z}
    - {from: gait.C.target.yaw, to: C.target.yaw}
    - {from: gait.C.stance, to: C.stance}
    - {from: C.attached, to: monitor.C.attached}
    - {from: C.limit_margin, to: monitor.C.limit_margin}
    - {from: C.ik_error, to: monitor.C.ik_error}
    # branch D
    - {from: body.pos.x, to: D.body.x}
    - {from: body.pos.y, to: D.body.y}
    - {from: body.yaw, to: D.body.yaw}
    - {from: gait.D.target.x, to: D.target.x}
    - {from: gait.D.target.y, to: D.target.y}
    - {from: gait.D.target.z, to: D.target.z}
    - {from: gait.D.target.yaw, to: D.target.yaw}
    - {from: gait.D.stance, to: D.stance}
    - {from: D.attached, to: monitor.D.attached}
    - {from: D.limit_margin, to: monitor.D.limit_margin}
    - {from: D.ik_error, to: monitor.D.ik_error}
  record: [gait.reached, gait.done, gait.period, gait.clearance, gait.path_cost, body.pos.x,
           body.pos.y, monitor.n_attached, monitor.limit_margin, monitor.ik_error,
           A.attached, B.attached, C.attached, D.attached]
  stop_when: {signal: gait.done, above: 0.5}
metrics:
  reached:             {fn: success, signal: gait.reached}
  min_clearance_m:     {fn: minimum, signal: gait.clearance, unit: m}
  min_attached:        {fn: minimum, signal: monitor.n_attached}
  min_limit_margin_deg: {fn: minimum, signal: monitor.limit_margin, unit: deg}
  max_ik_error_mm:     {fn: peak, signal: monitor.ik_error, unit: mm}
  path_cost_m:         {fn: final, signal: gait.path_cost, unit: m}
