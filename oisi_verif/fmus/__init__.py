"""FMU packaging of the model units: FMI 2.0 co-simulation FMUs (pythonfmu) generated from
each unit's declared variables (``export``, ``slave``), the ``--backend fmu`` of
``simulate`` (``backend``) and SSP 1.0 export/import of scenarios (``ssp``)."""
