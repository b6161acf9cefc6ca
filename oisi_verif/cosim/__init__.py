"""The co-simulation engine: variables, units, FMUs, systems, the master, observers.

The engine knows nothing of docking: models live in other packages and reach the
engine only by subclassing :class:`~oisi_verif.cosim.unit.Unit` and registering.
"""
