# Two masses coupled by a spring, each in its own unit (force-displacement coupling).
# m1 is tied to the ground by k; m2 is free; the coupling spring k_c acts on both.
name: two-mass
system:
  step: 0.001                # base communication step [s]
  stop_time: 2.0             # [s]
  algorithm: gauss-seidel
  units:
    m1: {type: oisi.lib.oscillator, parameters: {m: 1.0, k: 10.0, k_c: 20.0, x0: 0.1}}
    m2: {type: oisi.lib.oscillator, step_multiple: 1, parameters: {m: 2.0, k_c: 20.0}}
  connections:
    - {from: m1.x, to: m2.x_c}
    - {from: m2.x, to: m1.x_c}
  record: [m1.x, m2.x, m1.f_c]
  events:
    - {at: 1.0, bias: {m2.f: 0.5}}
