"""The docking scenarios in the compiled execution (the benchmark's configuration) give
the Python execution's results bit for bit: every output of every unit, every tick."""

import pytest

from oisi_verif.cosim.simulate import prepare, simulate
from oisi_verif.cosim.variables import Causality


def _all_outputs(path):
    _, master, _ = prepare(path, stop_time=0.01)
    return [f"{n}.{v.name}" for n, e in master.system.entries.items()
            for v in e.unit.variables if v.causality is Causality.OUTPUT]


@pytest.mark.parametrize("ctrl", ["compliant", "impedance"])
def test_docking_compiled_equals_python(ctrl):
    path = f"scenarios/dock_{ctrl}.yml"
    names = _all_outputs(path)
    py = simulate(path, record=names, execution="python")
    _, master, _ = prepare(path, record=names, execution="compiled")
    master.run()
    assert master.compiled is not None, master.compiled_why
    co = simulate(path, record=names, execution="compiled")
    assert py.info.stopped_by == co.info.stopped_by and py.info.ticks == co.info.ticks
    assert (py.time == co.time).all()
    differ = [n for n in names if not (py.signals[n] == co.signals[n]).all()]
    assert not differ
    assert len(names) >= 150
