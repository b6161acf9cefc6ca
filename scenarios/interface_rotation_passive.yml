# Rotational tolerance of the passive interface: the success range of the yaw error at zero offset.
# One docking trial as in the paper's test (Sec. V-A): the active interface on a compliant
# mount (the position-controlled arm and its force sensor, lumped) approaches the fixed
# passive interface along -Z from 32 mm above the seat at 30 mm/s, to 6 mm below it.
# Success (the interface issue's rule): docked (Hall) with a residual lateral error
# < 0.5 mm and a seat depth within 0.5 mm at the end of the 2 s trial.
name: interface-rotation-passive
parameters:
  offset_mm:     {value: 0.0, unit: mm}
  offset_dir_deg: {value: 0.0, unit: deg}
  yaw_deg:       {value: 0.0, unit: deg, to: [approach.yaw]}
  mu:            {value: 0.2, unit: "1", to: [contact.mu]}
  R_o_mm:        {value: 47.5, unit: mm, to: [contact.R_o]}
  R_i_mm:        {value: 30.0, unit: mm, to: [contact.R_i]}
  H_mm:          {value: 30.0, unit: mm, to: [contact.H]}
  h_mm:          {value: 4.0, unit: mm, to: [contact.h]}
  beta_deg:      {value: 30.0, unit: deg, to: [contact.beta]}
bindings:
  - {polar: {r: offset_mm, angle: offset_dir_deg}, to_x: approach.dx, to_y: approach.dy}
space:
  yaw_deg: {range: [-45.0, 45.0]}
system:
  step: 0.005
  stop_time: 2.0
  algorithm: jacobi          # the contact unit takes the mount pose at the step start
  units:
    approach: {type: oisi.interface.approach,
               parameters: {z0: 0.032, speed: 0.03, overtravel: 0.006}}
    contact: {type: oisi.interface.contact,
              parameters: {counterpart: passive, substep: 0.0005}}
  connections:
    - {from: approach.mount.pos.x, to: contact.mount.pos.x}
    - {from: approach.mount.pos.y, to: contact.mount.pos.y}
    - {from: approach.mount.pos.z, to: contact.mount.pos.z}
    - {from: approach.mount.quat.w, to: contact.mount.quat.w}
    - {from: approach.mount.quat.x, to: contact.mount.quat.x}
    - {from: approach.mount.quat.y, to: contact.mount.quat.y}
    - {from: approach.mount.quat.z, to: contact.mount.quat.z}
    - {from: approach.mount.twist.vx, to: contact.mount.twist.vx}
    - {from: approach.mount.twist.vy, to: contact.mount.twist.vy}
    - {from: approach.mount.twist.vz, to: contact.mount.twist.vz}
    - {from: approach.mount.twist.wx, to: contact.mount.twist.wx}
    - {from: approach.mount.twist.wy, to: contact.mount.twist.wy}
    - {from: approach.mount.twist.wz, to: contact.mount.twist.wz}
  record: [contact.docked, contact.lateral_error, contact.seat_depth, contact.rel.yaw,
           contact.contact.wrench.fz, contact.contact.wrench.fx]
metrics:
  docked_flag:     {fn: success, signal: contact.docked}
  lateral_error_mm: {fn: final, signal: contact.lateral_error, unit: mm}
  seat_depth_mm:   {fn: norm, signals: [contact.seat_depth], unit: mm}
  residual_yaw_deg: {fn: norm, signals: [contact.rel.yaw], unit: deg}
  peak_fz_N:       {fn: peak_abs, signal: contact.contact.wrench.fz}
  docked:
    fn: all_of
    conditions: [docked_flag, {lateral_error_mm: {below: 0.5}}, {seat_depth_mm: {below: 0.5}}]
