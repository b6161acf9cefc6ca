"""Controllers of the docking arm (1 kHz units) and their loop analysis.

- :mod:`~oisi_verif.control.ik`: damped-least-squares inverse kinematics;
- :mod:`~oisi_verif.control.trajectory`: approach trajectories (minimum jerk, constant feed);
- :mod:`~oisi_verif.control.units`: ``oisi.control.position`` (Cartesian position control),
  ``oisi.control.compliant`` (eqs 6-7 over the position loop), ``oisi.control.impedance``
  (Cartesian impedance in torque mode, the KUKA-like baseline);
- :mod:`~oisi_verif.control.loop_analysis`: sampled linear model of the compliant loop,
  margins over contact stiffness (python-control).
"""
