"""The docking trial's MCAP carries the interface geometry for Foxglove's 3D panel."""

import json
from pathlib import Path

import pytest
from mcap.reader import make_reader

from oisi_verif.cosim.simulate import simulate
from oisi_verif.evidence.mcap_observer import McapObserver

TRIAL = Path(__file__).resolve().parents[2] / "scenarios" / "interface_docking_trial.yml"


@pytest.mark.parametrize("counterpart", ["passive", "lightweight"])
def test_scene_has_the_counterpart_and_the_active_ring_each_in_its_frame(tmp_path, counterpart):
    path = tmp_path / "trial.mcap"
    simulate(
        str(TRIAL),
        overrides={"contact.counterpart": counterpart},
        observers=[McapObserver(path)],
        stop_time=0.2,
    )
    frames, entities = set(), {}
    with open(path, "rb") as f:
        for _schema, channel, message in make_reader(f, validate_crcs=True).iter_messages():
            data = json.loads(message.data)
            if channel.topic == "/tf":
                frames.add(data["child_frame_id"])
            if channel.topic == "/scene":
                for e in data["entities"]:
                    entities[e["id"]] = e
    assert "contact/active" in frames
    # the counterpart rides in its own frame (it moves with the chassis when there is one)
    assert "contact/chassis" in frames
    ring = entities["contact/active-ring"]
    assert ring["frame_id"] == "contact/active"
    tri = ring["triangles"][0]
    # an indexed mesh of the ring between R_i and R_o, heights within [0, H]
    radii = [(p["x"] ** 2 + p["y"] ** 2) ** 0.5 for p in tri["points"]]
    assert min(radii) == pytest.approx(0.030) and max(radii) == pytest.approx(0.0475)
    assert all(-1e-9 <= p["z"] <= 0.030 + 1e-9 for p in tri["points"])
    assert len(tri["indices"]) % 3 == 0 and max(tri["indices"]) < len(tri["points"])
    assert entities["contact/counterpart"]["frame_id"] == "contact/chassis"
