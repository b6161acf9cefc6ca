# Pose recognition before docking (paper Sec. IV-A, V-B): the stereo D405 pair in the
# active interface, LED on, dark scene, looks at an ArUco-marked module. The end
# effector E is at the world origin; the module G faces it at `distance_m` along z_E,
# offset laterally by `lateral_mm` in the direction `lateral_dir_deg`, and tilted by
# `tilt_deg` about an axis of its face at `tilt_axis_deg`. A few 30 Hz frames are taken;
# `pos_error_mm` is the largest position error of a published (valid) estimate against
# the truth (+inf when no frame is valid, so a lost marker fails an upper bound).
#
# Operating envelope (chosen here; the paper gives no figure): 0.1-0.5 m, lateral offset
# up to 40 mm in any direction, tilt up to 30 deg about any axis of the module face.
name: vision-envelope
parameters:
  distance_m:      {value: 0.25, unit: m, to: [cam.module.pos.z]}
  lateral_mm:      {value: 0.0, unit: mm}
  lateral_dir_deg: {value: 0.0, unit: deg}
  tilt_deg:        {value: 0.0, unit: deg}
  tilt_axis_deg:   {value: 0.0, unit: deg}
  led:             {value: true, to: [cam.led_on]}
  ambient_lx:      {value: 0.0, unit: lx, to: [cam.ambient]}
bindings:
  - {polar: {r: lateral_mm, angle: lateral_dir_deg}, to_x: cam.module.pos.x, to_y: cam.module.pos.y}
  # the module faces the cameras (180 deg about x), then tilts about an axis of its face
  - tilt: {angle: tilt_deg, azimuth: tilt_axis_deg}
    base: [0.0, 1.0, 0.0, 0.0]
    to_quat: [cam.module.quat.w, cam.module.quat.x, cam.module.quat.y, cam.module.quat.z]
space:
  distance_m:      {range: [0.10, 0.50]}
  lateral_mm:      {range: [0.0, 40.0]}
  lateral_dir_deg: {range: [0.0, 360.0]}
  tilt_deg:        {range: [0.0, 30.0]}
  tilt_axis_deg:   {range: [0.0, 360.0]}
seed_to: [cam.seed]
system:
  step: 0.001
  stop_time: 0.1
  units:
    cam:
      type: oisi.vision.camera_pair
      step_multiple: 33
      parameters: {marker_size: 0.04, noise: true, blur: true}
  record: [cam.valid, cam.err.pos, cam.err.rot, cam.n_cameras, cam.rms]
metrics:
  pos_error_mm: {fn: peak_abs, signal: cam.err.pos, start_when: cam.valid, unit: mm,
                 empty_value: .inf}
  rot_error_deg: {fn: peak_abs, signal: cam.err.rot, start_when: cam.valid, unit: deg,
                  empty_value: .inf}
  valid: {fn: success, signal: cam.valid}
