"""Reading a run back from an MCAP file written by ``McapObserver`` (CRCs validated).

``read_run(path)`` gives the metadata records, the attachments, the message count of
each topic, the events, and the signals as numpy arrays: ``run.series("x.x")`` ->
``(t [s], values)``; ``run.units["x.x"]`` is the SI unit from the channel's schema.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from mcap.reader import make_reader

from ..errors import OisiError
from .mcap_observer import EVENTS_TOPIC, SIGNALS_PREFIX


@dataclass
class McapRun:
    path: Path
    metadata: dict[str, dict[str, str]] = field(default_factory=dict)
    attachments: dict[str, bytes] = field(default_factory=dict)
    topics: dict[str, tuple[str, int]] = field(default_factory=dict)  # topic -> (schema, n)
    events: list[dict] = field(default_factory=list)
    units: dict[str, str] = field(default_factory=dict)  # "unit.var" -> SI unit
    descriptions: dict[str, str] = field(default_factory=dict)
    _t: dict[str, np.ndarray] = field(default_factory=dict)  # unit -> times [s]
    _v: dict[str, np.ndarray] = field(default_factory=dict)  # "unit.var" -> values

    @property
    def signal_names(self) -> list[str]:
        return list(self._v)

    def series(self, name: str) -> tuple[np.ndarray, np.ndarray]:
        """``(time [s], values)`` of signal ``unit.var``."""
        if name not in self._v:
            raise KeyError(f"{self.path}: no signal '{name}' (has {', '.join(self._v)})")
        return self._t[name.split(".", 1)[0]], self._v[name]

    @property
    def result(self) -> dict[str, Any]:
        """The ``oisi.result`` record, values decoded from JSON where they are JSON."""
        return {k: _decode(v) for k, v in self.metadata.get("oisi.result", {}).items()}

    def record(self, name: str) -> dict[str, Any]:
        return {k: _decode(v) for k, v in self.metadata.get(name, {}).items()}


def _decode(v: str) -> Any:
    try:
        return json.loads(v)
    except (TypeError, ValueError):
        return v


def _leaves(schema: dict, prefix: str = "") -> dict[str, dict]:
    out = {}
    for key, sub in (schema.get("properties") or {}).items():
        name = f"{prefix}{key}"
        if sub.get("type") == "object":
            out.update(_leaves(sub, name + "."))
        else:
            out[name] = sub
    return out


def _flatten(msg: dict, prefix: str, out: dict) -> None:
    for k, v in msg.items():
        if isinstance(v, dict):
            _flatten(v, f"{prefix}{k}.", out)
        else:
            out[f"{prefix}{k}"] = v


def read_run(path: str | Path, *, signals: bool = True) -> McapRun:
    """Read an MCAP file of one run; ``OisiError`` if it is not a valid MCAP file."""
    p = Path(path)
    run = McapRun(p)
    rows: dict[str, list[dict]] = {}
    try:
        with open(p, "rb") as f:
            reader = make_reader(f, validate_crcs=True)
            summary = reader.get_summary()
            if summary is None:
                raise OisiError(f"{p}: MCAP file has no summary (not finished?)")
            counts = summary.statistics.channel_message_counts if summary.statistics else {}
            leaf_info: dict[str, dict[str, dict]] = {}
            for ch in summary.channels.values():
                sch = summary.schemas.get(ch.schema_id)
                run.topics[ch.topic] = (sch.name if sch else "", counts.get(ch.id, 0))
                if ch.topic.startswith(SIGNALS_PREFIX) and sch is not None:
                    unit = ch.topic[len(SIGNALS_PREFIX) :]
                    leaf_info[unit] = _leaves(json.loads(sch.data))
            for md in reader.iter_metadata():
                run.metadata[md.name] = dict(md.metadata)
            for att in reader.iter_attachments():
                run.attachments[att.name] = bytes(att.data)
            wanted = None if signals else [EVENTS_TOPIC]
            for _, ch, msg in reader.iter_messages(topics=wanted):
                if ch.topic == EVENTS_TOPIC:
                    run.events.append(json.loads(msg.data))
                elif ch.topic.startswith(SIGNALS_PREFIX):
                    flat: dict = {}
                    _flatten(json.loads(msg.data), "", flat)
                    rows.setdefault(ch.topic[len(SIGNALS_PREFIX) :], []).append(flat)
    except OisiError:
        raise
    except Exception as exc:
        raise OisiError(f"{p}: not a readable MCAP file ({type(exc).__name__}: {exc})") from exc
    for unit, items in rows.items():
        run._t[unit] = np.array([r["t"] for r in items], dtype=float)
        for name, info in leaf_info.get(unit, {}).items():
            if name == "t" or info.get("type") == "string":
                continue
            full = f"{unit}.{info.get('title', name)}"
            run._v[full] = np.array(
                [np.nan if r.get(name) is None else float(r[name]) for r in items], dtype=float
            )
            run.units[full] = info.get("unit", "")
            run.descriptions[full] = info.get("description", "")
    return run
