"""Unit backends are plug-ins (entry-point group ``oisi_verif.backends``): the engine
does not import the FMU layer, and an unknown backend is a clear error."""

import pytest

from oisi_verif.cosim.backends import backend_names, unit_factory
from oisi_verif.cosim.simulate import prepare
from oisi_verif.errors import ConfigError


def test_the_fmu_backend_is_found_through_its_entry_point():
    from oisi_verif.fmus.backend import fmu_unit_for

    assert backend_names()[0] == "native" and "fmu" in backend_names()
    assert unit_factory("fmu") is fmu_unit_for


def test_an_unknown_backend_names_the_field_and_the_installed_ones():
    with pytest.raises(ConfigError) as err:
        prepare("scenarios/two_mass.yml", backend="fmi-9")
    msg = str(err.value)
    assert "two_mass.yml" in msg and "field 'backend'" in msg
    assert "unknown backend 'fmi-9'" in msg and "native, fmu" in msg
