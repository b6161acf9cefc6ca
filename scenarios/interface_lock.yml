# Locking module (paper Sec. III-A): lock, active motor fails, passive-side unlock.
# 0.1 s: the control module commands lock -> extraction, maintenance, contraction, end dwell
#        with the design preload (200 N);
# 1.0 s: the active motor fails; 1.2 s: an unlock command on the active side does nothing;
# 1.6 s: the passive side turns its hook ring in reverse and releases the hooks.
name: interface-lock
system:
  step: 0.001
  stop_time: 3.5
  algorithm: gauss-seidel
  units:
    lock: {type: oisi.interface.locking, parameters: {preload_target: 200.0}}
  connections: []
  record: [lock.phase, lock.locked, lock.preload, lock.hook.z, lock.cam.angle,
           lock.encoder.angle, lock.passive.angle, lock.motor.current,
           lock.passive.motor.current, lock.overlap]
  events:
    - {at: 0.1, set: {lock.cmd: 1}}
    - {at: 1.0, set: {lock.cmd: 0, lock.fault: true}}
    - {at: 1.2, set: {lock.cmd: -1}}
    - {at: 1.6, set: {lock.passive.cmd: -1}}
metrics:
  locked_once:     {fn: ever, signal: lock.locked}
  time_to_lock_s:  {fn: time_to, signal: lock.locked, above: 0.5}
  peak_preload_N:  {fn: peak, signal: lock.preload}
  highest_phase:   {fn: peak, signal: lock.phase}
  locked_at_end:   {fn: final, signal: lock.locked}
  lock_sequence_ok:
    fn: all_of
    conditions: [locked_once, {highest_phase: {above: 2.5}}, {peak_preload_N: {above: 180.0}}]
  recovered:
    fn: all_of
    conditions: [locked_once, {locked_at_end: {below: 0.5}}]
