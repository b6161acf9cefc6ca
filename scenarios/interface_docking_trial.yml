# One docking trial (paper Sec. V-A): the active interface on a compliant mount (the
# position-controlled arm and its force sensor, lumped) approaches the fixed passive
# interface along -Z from 32 mm above the seat with a 20 mm lateral offset, at 30 mm/s,
# to 6 mm below the seat (the axial mount spring then presses with 24 N).
# Override approach.dx/dy/yaw, contact.counterpart (passive | lightweight), contact.mu, ...
name: interface-docking-trial
system:
  step: 0.005
  stop_time: 2.0
  algorithm: jacobi          # the contact unit takes the mount pose at the step start
  units:
    approach: {type: oisi.interface.approach,
               parameters: {dx: 0.020, dy: 0.0, yaw: 0.0, z0: 0.032, speed: 0.03,
                            overtravel: 0.006}}
    contact: {type: oisi.interface.contact,
              parameters: {counterpart: passive, mu: 0.2, substep: 0.0005}}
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
  record: [contact.rel.pos.x, contact.rel.pos.y, contact.rel.pos.z, contact.rel.yaw,
           contact.contact.wrench.fx, contact.contact.wrench.fz, contact.sensor.wrench.fz,
           contact.penetration, contact.contact.count, contact.hall.b, contact.docked]
