"""The standard interface: design parameters and closed-form tolerance (eqs 1-4),
guide-ring geometry, landing map, contact mechanics and locking module units,
and the docking-trial tolerance mapping.

Modules, in the order of the paper's section III:

- :mod:`.design` -- Table III parameters, Table I/II variants, eqs 1-4;
- :mod:`.casadi_model` -- the same formulas symbolically: sensitivities, design optimisation;
- :mod:`.geometry` -- the explicit guide-ring surface and the lightweight plate;
- :mod:`.landing_map` -- the paper's vertex rule made computational;
- :mod:`.contact` -- rigid-body contact mechanics (Hunt-Crossley, regularised Coulomb);
- :mod:`.units` -- co-simulation units ``oisi.interface.contact`` and ``oisi.interface.locking``;
- :mod:`.locking` -- the cylindrical-cam locking module;
- :mod:`.tolerance` -- docking trials, success classification, boundary bisection.
"""
