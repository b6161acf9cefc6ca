# The vision unit alone, in the dark: the end effector holds still 0.3 m from a module
# tilted by 20 deg. The LED goes off at 0.5 s and back on at 1.0 s: the estimate must
# turn invalid without an error, its latency (age of the held estimate) must grow, and
# the estimate must come back when the light does. 30.3 Hz: step_multiple 33 on 1 ms.
name: vision-led-outage
system:
  step: 0.001
  stop_time: 1.5
  units:
    cam:
      type: oisi.vision.camera_pair
      step_multiple: 33
      parameters: {seed: 7, led_on: true, ambient: 0.0,
                   ee.pos.x: 0.2, ee.pos.y: 0.1, ee.pos.z: 0.4,
                   ee.quat.w: 1.0, ee.quat.x: 0.0, ee.quat.y: 0.0, ee.quat.z: 0.0,
                   module.pos.x: 0.2, module.pos.y: 0.1, module.pos.z: 0.7,
                   module.quat.w: 0.0, module.quat.x: 0.984808, module.quat.y: 0.0,
                   module.quat.z: 0.173648}
  connections: []
  record: [cam.valid, cam.latency, cam.err.pos, cam.err.rot, cam.n_cameras, cam.rms]
  events:
    - {at: 0.5, set: {cam.led_on: false}}
    - {at: 1.0, set: {cam.led_on: true}}
