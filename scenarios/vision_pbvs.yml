# Position-based visual servoing to the pre-docking pose (paper Sec. V-B, Fig. 11 "Recognize").
# An ideal velocity-controlled end effector (oisi.vision.kinematic_ee) starts 0.45 m from a
# module tilted by 10 deg and 5 deg; the stereo D405 vision unit (30.3 Hz: step_multiple 33
# on the 1 ms base step) estimates the module pose in the dark with the LED on; the PBVS
# controller (same rate, direct feed-through) drives the end effector to 0.15 m in front
# of the module, facing it. Replace `ee` by the arm units to close the loop through the
# manipulator dynamics.
name: vision-pbvs
system:
  step: 0.001
  stop_time: 10.0
  algorithm: gauss-seidel
  units:
    ee:
      type: oisi.vision.kinematic_ee
      parameters: {pos0.x: 0.0, pos0.y: 0.0, pos0.z: 0.0,
                   quat0.w: 1.0, quat0.x: 0.0, quat0.y: 0.0, quat0.z: 0.0}
    cam:
      type: oisi.vision.camera_pair
      step_multiple: 33
      parameters: {seed: 1, led_on: true, ambient: 0.0, marker_size: 0.04,
                   module.pos.x: 0.05, module.pos.y: -0.03, module.pos.z: 0.45,
                   module.quat.w: 0.043453, module.quat.x: 0.995247,
                   module.quat.y: -0.003802, module.quat.z: 0.087073}
    pbvs:
      type: oisi.vision.pbvs
      step_multiple: 33
      parameters: {standoff: 0.15, K_p: 1.5, K_r: 1.5, v_max: 0.1, omega_max: 0.3,
                   control_period: 0.033}
  connections:
    - {from: ee.ee.pos.x, to: cam.ee.pos.x}
    - {from: ee.ee.pos.y, to: cam.ee.pos.y}
    - {from: ee.ee.pos.z, to: cam.ee.pos.z}
    - {from: ee.ee.quat.w, to: cam.ee.quat.w}
    - {from: ee.ee.quat.x, to: cam.ee.quat.x}
    - {from: ee.ee.quat.y, to: cam.ee.quat.y}
    - {from: ee.ee.quat.z, to: cam.ee.quat.z}
    - {from: ee.ee.pos.x, to: pbvs.ee.pos.x}
    - {from: ee.ee.pos.y, to: pbvs.ee.pos.y}
    - {from: ee.ee.pos.z, to: pbvs.ee.pos.z}
    - {from: ee.ee.quat.w, to: pbvs.ee.quat.w}
    - {from: ee.ee.quat.x, to: pbvs.ee.quat.x}
    - {from: ee.ee.quat.y, to: pbvs.ee.quat.y}
    - {from: ee.ee.quat.z, to: pbvs.ee.quat.z}
    - {from: cam.est.pos.x, to: pbvs.est.pos.x}
    - {from: cam.est.pos.y, to: pbvs.est.pos.y}
    - {from: cam.est.pos.z, to: pbvs.est.pos.z}
    - {from: cam.est.quat.w, to: pbvs.est.quat.w}
    - {from: cam.est.quat.x, to: pbvs.est.quat.x}
    - {from: cam.est.quat.y, to: pbvs.est.quat.y}
    - {from: cam.est.quat.z, to: pbvs.est.quat.z}
    - {from: cam.valid, to: pbvs.valid}
    - {from: pbvs.cmd.vel.x, to: ee.cmd.vel.x}
    - {from: pbvs.cmd.vel.y, to: ee.cmd.vel.y}
    - {from: pbvs.cmd.vel.z, to: ee.cmd.vel.z}
    - {from: pbvs.cmd.omega.x, to: ee.cmd.omega.x}
    - {from: pbvs.cmd.omega.y, to: ee.cmd.omega.y}
    - {from: pbvs.cmd.omega.z, to: ee.cmd.omega.z}
  record: [ee.ee.pos.x, ee.ee.pos.y, ee.ee.pos.z, cam.valid, cam.err.pos, cam.err.rot,
           cam.latency, cam.n_cameras, pbvs.err.pos, pbvs.err.rot, pbvs.converged]
  stop_when: {signal: pbvs.converged, above: 0.5}
