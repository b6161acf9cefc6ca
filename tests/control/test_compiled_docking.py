"""The docking scenarios in the compiled execution (the benchmark's configuration) give
the Python execution's results bit for bit: every output of every unit, every tick; the
docking monitor's kernel (seated state included) equals its ``do_step``."""

import numpy as np
import pytest

from oisi_verif.control.monitor import DockingMonitor
from oisi_verif.cosim.compiled import values_to_x
from oisi_verif.cosim.simulate import prepare, simulate
from oisi_verif.cosim.variables import Causality


def _all_outputs(path):
    _, master, _ = prepare(path, stop_time=0.01)
    return [
        f"{n}.{v.name}"
        for n, e in master.system.entries.items()
        for v in e.unit.variables
        if v.causality is Causality.OUTPUT
    ]


@pytest.mark.parametrize("ctrl", ["compliant", "impedance"])
def test_docking_compiled_equals_python(ctrl):
    path = f"scenarios/dock_{ctrl}.yml"
    names = _all_outputs(path)
    assert "mon.seated" in names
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
    # the run stops on the seated state, at least the settle time after the Hall flag
    assert "mon.seated" in co.info.stopped_by
    seated, docked = co.signals["mon.seated"], co.signals["contact.docked"]
    assert seated[-1] == 1.0 and seated[:-1].max() == 0.0
    t_docked = co.time[np.argmax(docked > 0.5)]
    assert co.time[-1] >= t_docked + 0.05 - 1e-9


def _monitor(**p):
    m = DockingMonitor("mon")
    m.setup({"window": 0.005, "settle_time": 0.004, **p})
    m.initialize(0.0)
    return m


def test_monitor_kernel_equals_do_step_through_a_rebound():
    """Seat depth enters the tolerance, leaves it (a rebound), comes back and stays; a NaN
    and a lateral offset interrupt the hold. The kernel over the value array and the
    Python step give the same outputs bit for bit, every sample."""
    rng = np.random.default_rng(7)
    depth = [
        2e-3,
        5e-4,
        5e-5,
        -3e-5,
        9e-5,
        1.5e-4,
        8e-5,
        2e-5,
        1e-6,
        -4e-7,
        3e-7,
        1e-6,
        2e-6,
        1e-6,
        np.nan,
        1e-6,
        1e-6,
        1e-6,
        1e-6,
        1e-6,
        1e-6,
        1e-6,
        1e-6,
        1e-6,
    ]
    lat = [1e-3] * 3 + [1e-4] * 14 + [3e-4] + [1e-5] * 6
    py, ke = _monitor(), _monitor()
    x = values_to_x(ke)
    step = ke.kernel_step(x)
    cls = DockingMonitor
    seen = []
    for k, (d, e) in enumerate(zip(depth, lat)):
        F = rng.normal(size=6)
        n = 1.0 if k >= 2 else 0.0
        py.F_r, py.n_contacts, py.seat_depth, py.lateral_error = F, n, d, e
        py.do_step(k * 1e-3, 1e-3)
        i = cls.F_r.index
        x[i : i + 6] = F
        x[cls.n_contacts.index], x[cls.seat_depth.index], x[cls.lateral_error.index] = n, d, e
        assert step.kernel(k * 1e-3, 1e-3, x, *step.args) == 0
        for name in ("seated", "in_contact", "t_contact"):
            assert float(py.get_value(name)) == x[cls.__dict__[name].index], (k, name)
        o = cls.F_qs.index
        assert (np.asarray(py.F_qs) == x[o : o + 6]).all()
        seen.append(bool(py.seated))
    # within tolerance from sample 3 on; out at 5 (0.15 mm), at 14 (NaN) and at 17
    # (lateral 0.3 mm); four samples in a row are needed (4 ms at 1 kHz)
    assert [k for k, s in enumerate(seen) if s] == [9, 10, 11, 12, 13, 21, 22, 23]


def test_monitor_refuses_a_negative_tolerance():
    from oisi_verif.errors import ConfigError

    with pytest.raises(ConfigError, match="seat_tol") as exc:
        _monitor(seat_tol=-1e-4)
    assert exc.value.field == "seat_tol"
