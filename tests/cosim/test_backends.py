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


def test_the_built_in_units_come_from_entry_points_by_prefix(tmp_path):
    """The engine lists no model: the prefixes and modules are the package's entry
    points, and asking for a library unit imports neither OpenCV nor Pinocchio."""
    import subprocess
    import sys

    from oisi_verif.cosim.registry import unit_modules

    mods = unit_modules()
    assert mods["oisi.interface."] == (
        "oisi_verif.interface.design_unit",
        "oisi_verif.interface.units",
    )
    assert {"oisi.lib.", "oisi.arm.", "oisi.control.", "oisi.vision.", "oisi.crawling."} <= set(
        mods
    )
    code = (
        "import sys\n"
        "from oisi_verif.cosim.registry import get_unit_class\n"
        "get_unit_class('oisi.lib.gain')\n"
        "names = [n for n in ('cv2', 'pinocchio') if n in sys.modules]\n"
        "print(names)\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=tmp_path
    )
    assert out.stdout.strip() == "[]"
