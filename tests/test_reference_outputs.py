"""Every docking and interface scenario gives its stored outputs bit for bit, in both
executions (tests/reference_outputs.py): at the nominal point here, at 20 campaign points
per docking scenario in the slow set. A change that is meant to move the outputs
regenerates the stored set and says why."""

import json

import pytest

from tests import reference_outputs as ro


def _stored(path):
    if not path.exists():
        pytest.fail(f"{path} missing: python -m tests.reference_outputs --write")
    return json.loads(path.read_text())


@pytest.mark.parametrize("execution", ["compiled", "python"])
@pytest.mark.parametrize("name", ro.SCENARIOS)
def test_nominal_outputs_are_the_stored_ones(name, execution):
    stored = _stored(ro.NOMINAL_FILE)[name]
    if execution == "compiled" and not stored["compiled"]:
        pytest.skip(f"{name} is outside the compiled execution's scope")
    got = ro.fingerprint(name, execution)
    diff = ro.differences(stored, got)
    assert not diff, f"{name} ({execution}):\n  " + "\n  ".join(diff[:20])


@pytest.mark.slow
@pytest.mark.parametrize("execution", ["compiled", "python"])
@pytest.mark.parametrize("name", ro.DOCKING)
def test_campaign_points_give_the_stored_outputs(name, execution):
    rows = _stored(ro.POINTS_FILE)[name]
    assert len(rows) == ro.N_POINTS
    if execution == "compiled" and not _stored(ro.NOMINAL_FILE)[name]["compiled"]:
        pytest.skip(f"{name} is outside the compiled execution's scope")
    # the points are the generator's: a changed space or generator is a changed set
    assert [r["point"] for r in rows] == json.loads(json.dumps(ro.campaign_points(name)))
    bad = []
    for i, row in enumerate(rows):
        diff = ro.differences(row["fingerprint"], ro.fingerprint(name, execution, row["point"]))
        if diff:
            bad.append(f"point {i} {row['point']}: " + "; ".join(diff[:3]))
    assert not bad, f"{name} ({execution}):\n  " + "\n  ".join(bad)


def test_a_moved_output_is_reported_with_its_values():
    a = {
        "ticks": 3,
        "stopped_by": "",
        "time": "t",
        "signals": {"u.y": "1", "u.z": "2"},
        "last": {"u.y": 1.0, "u.z": 2.0},
    }
    b = {**a, "signals": {"u.y": "1", "u.z": "3"}, "last": {"u.y": 1.0, "u.z": 2.5}}
    assert ro.differences(a, a) == []
    assert ro.differences(a, b) == ["u.z: last value stored 2.0, got 2.5"]
