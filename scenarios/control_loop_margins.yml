# Loop analysis of the compliant docking loop (eqs 6-7) along Z: the sampled (1 kHz) linear
# model of the inner position loop, the contact stiffness in series with the structure and
# the force-control gain K_f of dock_compliant.yml, swept over contact stiffness 1e3-1e9 N/m
# (python-control; oisi_verif/control/loop_analysis.py). No dynamics: stop_time 0.
name: control-loop-margins
parameters:
  K_f_m_per_N: {value: 1.0e-6, unit: m/N, to: [loop.K]}
system:
  step: 0.001
  stop_time: 0.0
  units:
    loop: {type: oisi.control.loop_margins, parameters: {axis: 2, k_c_min: 1.0e3, k_c_max: 1.0e9}}
metrics:
  gain_margin_db:   {fn: final, signal: loop.gain_margin_min_db}
  phase_margin_deg: {fn: final, signal: loop.phase_margin_min_deg}
  stable:           {fn: final, signal: loop.stable}
  gain_factor:      {fn: final, signal: loop.gain_factor}
