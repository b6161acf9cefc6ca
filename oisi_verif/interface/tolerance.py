"""Docking-trial tolerance mapping (paper section V-A, Fig. 10).

Two trial models (``TrialParams.model``):

- ``"rig"`` (default): the paper's test set-up, the co-simulation of
  ``scenarios/rig_docking_trial.yml`` -- the KUKA iiwa in position control carries the
  active interface (on the F/T sensor) straight down onto the passive interface or the
  lightweight plate, which rides on the moving chassis (:mod:`.chassis`). The trial's
  misalignment is the chassis' start pose: displaced by (dx, dy) and turned by ``yaw``
  from the nominal target (so the active is misaligned by (-dx, -dy) and -yaw relative to
  the counterpart; the ring's 90-degree and mirror symmetry make the two the same
  boundary).
- ``"mount"``: the simplified model for quick studies -- the active interface on a lumped
  compliant mount (``oisi.interface.contact`` defaults) moved by ``oisi.interface.approach``
  against a fixed counterpart, stepped in a Python loop with a fixed communication step
  (``TrialParams.step``; the engine runs the same pair from
  ``scenarios/interface_docking_trial.yml``). Its mount numbers are chosen, not measured:
  never use it for a requirement.

Outcome (at the end of the trial, or as soon as the model is at rest with a static mount):

- ``success``: ``docked`` (Hall) and lateral error < 0.5 mm and |seat depth| < 0.5 mm;
- ``slid_off``: the lateral error grew by more than 1 mm (pushed away from the centre);
- ``stalled``: resting more than H/2 above the seat (lobe on lobe);
- ``jammed``: anything else (engaged but not seated).

The success boundary is found along ``rays`` directions by a scan outwards from 0.6 times
the closed-form radius in ``scan_step`` steps to the first failure, then bisection to
``tol``; the inscribed radius is the smallest boundary radius. The rotational tolerance
is the same search on yaw at a given offset.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Callable, Mapping
from concurrent.futures import ProcessPoolExecutor
from dataclasses import asdict, dataclass, field, replace
from functools import lru_cache
from typing import Any

import numpy as np

from .contact_layout import P
from .design import TABLE_III, GuideRingDesign
from .units import ApproachUnit, ContactUnit

log = logging.getLogger(__name__)

__all__ = [
    "TrialParams",
    "TrialResult",
    "run_trial",
    "classify",
    "BoundaryResult",
    "success_boundary",
    "yaw_tolerance",
    "yaw_tolerance_vs_offset",
    "design_parameters",
]

_MOUNT = (
    ["mount.pos." + c for c in "xyz"]
    + ["mount.quat." + c for c in "wxyz"]
    + ["mount.twist." + c for c in ("vx", "vy", "vz", "wx", "wy", "wz")]
)


@dataclass(frozen=True)
class TrialParams:
    """One docking trial (SI). ``model``: ``"rig"`` or ``"mount"`` (module docstring).
    ``contact`` holds extra parameters of the contact unit (``mu``, ``substep``,
    ``chassis.mu_s``, ...); ``rig`` extra ``unit.param`` values of the rig scenario (e.g.
    ``ctrl.v_feed``), ``rig_scenario`` its file (None: the project's
    ``scenarios/rig_docking_trial.yml``). For the mount model: ``z0`` (default H + 2 mm,
    nan), ``speed``, ``overtravel``, ``duration``, ``step``, ``stop_at_rest``."""

    variant: str = "passive"
    model: str = "rig"
    z0: float = float("nan")
    speed: float = 0.03
    overtravel: float = 6.0e-3
    duration: float = 2.0
    step: float = 0.01
    lateral_tol: float = 0.5e-3
    depth_tol: float = 0.5e-3
    stop_at_rest: bool = True
    contact: Mapping[str, Any] = field(default_factory=dict)
    rig: Mapping[str, Any] = field(default_factory=dict)
    rig_scenario: str | None = None


@dataclass(frozen=True)
class TrialResult:
    outcome: str
    success: bool
    docked: bool
    lateral_error: float  # [m]
    seat_depth: float  # [m]
    yaw: float  # [rad], residual
    tilt: float  # [rad]
    t_end: float  # [s]
    max_force: float  # [N], largest |contact force| seen


def design_parameters(design: GuideRingDesign) -> dict[str, float]:
    return {"R_o": design.R_o, "R_i": design.R_i, "H": design.H, "h": design.h, "beta": design.beta}


def classify(
    docked: bool, lateral: float, depth: float, lateral0: float, H: float, p: TrialParams
) -> str:
    """Outcome name from the final state (see the module docstring)."""
    if docked and lateral < p.lateral_tol and abs(depth) < p.depth_tol:
        return "success"
    if lateral > lateral0 + 1.0e-3:
        return "slid_off"
    if depth > 0.5 * H:
        return "stalled"
    return "jammed"


def rig_scenario_path(p: TrialParams) -> str:
    """The rig trial's scenario file."""
    if p.rig_scenario:
        return str(p.rig_scenario)
    from ..paths import default_dir

    return str(default_dir("scenarios") / "rig_docking_trial.yml")


def rig_scenario(p: TrialParams):
    """The rig trial's scenario, loaded once per version of its files (a trial reads it
    for the overrides and runs it)."""
    from ..cosim.scenario import scenario_files

    path = rig_scenario_path(p)
    stamp = tuple((str(f), f.stat().st_mtime_ns) for f in scenario_files(path))
    return _load_rig_scenario(path, stamp)


@lru_cache(maxsize=8)
def _load_rig_scenario(path: str, stamp: tuple):
    from ..cosim.scenario import load_scenario

    return load_scenario(path)


#: the rig starts with the active's lobe tips this far above the counterpart's top [m]
#: (the trial's stand-off: H + 2 mm above the docked pose for the passive ring)
RIG_CLEARANCE = 2.0e-3


@lru_cache(maxsize=32)
def _stand_off_q(ctrl_items: tuple, d_standoff: float) -> tuple[float, ...]:
    """Joint positions of the rig's start: the tool at the stand-off pose of the position
    controller's plan (its IK, from the controller's own q0)."""
    from ..control.units import PositionController

    c = PositionController("ctrl")
    # T1 > 0 here: the stand-off pose does not depend on it, and the controller refuses a
    # zero transfer from a q0 that is not at the stand-off yet (that is what is solved)
    c.setup({**dict(ctrl_items), "d_standoff": d_standoff, "T1": 1.0})
    pl = c.plan
    q = c.ik.solve(
        np.array(c.q0, dtype=float), pl.p_standoff, pl.R_dock, where="rig stand-off pose", time=0.0
    )
    return tuple(float(v) for v in q)


@lru_cache(maxsize=32)
def _docked_geometry(variant: str, design: GuideRingDesign) -> tuple[float, float, float]:
    """(height of the docked tool frame -- the active's lobe-tip plane -- and of the
    counterpart's top, both in the counterpart frame C [m]; the tool's turn about the
    approach axis when seated [rad], modulo the 90-degree symmetry). The plan's docked
    orientation is R_T R_y(pi) R_z(yaw) (:func:`~oisi_verif.control.trajectory.R_flip`):
    yaw = atan2(R_21, -R_11) of the seated rotation."""
    from .contact import ContactModel

    m = ContactModel(design, variant)
    R, x_A = m.seated_pose()
    z_dock = float((x_A + R @ np.array([0.0, 0.0, design.H]))[2])
    yaw = math.atan2(R[1, 0], -R[0, 0]) % (0.5 * math.pi)
    return z_dock, float(m.p[P.TOP_C]), yaw


def rig_overrides(
    design: GuideRingDesign, dx: float, dy: float, yaw: float, p: TrialParams
) -> dict[str, Any]:
    """Parameter overrides of the rig scenario for one trial: the design, the counterpart,
    the chassis' start pose (the misalignment), the target of the position controller
    (the docked tool pose of this counterpart) and the arm's start at the stand-off pose
    ``RIG_CLEARANCE`` above the counterpart's top (the plan starts there: T1 = 0), solved
    by IK for the design. The rig scenario's counterpart is assumed level (its
    ``counterpart.quat`` the identity, as in the project's rig) -- the target is raised
    along world z."""
    ov: dict[str, Any] = {f"contact.{k}": v for k, v in design_parameters(design).items()}
    ov["contact.counterpart"] = p.variant
    ov["contact.chassis.start.x"] = float(dx)
    ov["contact.chassis.start.y"] = float(dy)
    ov["contact.chassis.start.yaw"] = float(yaw)
    ov.update({f"contact.{k}": v for k, v in p.contact.items()})
    ov.update(dict(p.rig))
    units = rig_scenario(p).raw["system"]["units"]
    ctrl = dict(units["ctrl"].get("parameters") or {})
    ctrl.update({k.split(".", 1)[1]: v for k, v in p.rig.items() if k.startswith("ctrl.")})
    cpar = dict(units["contact"].get("parameters") or {})
    z_dock, top, yaw_dock = _docked_geometry(p.variant, design)
    # the plan docks the tool frame (the active's lobe-tip plane) where the seated active
    # has it, turned as the seated active is; it starts RIG_CLEARANCE above the top
    ctrl["target.pos.z"] = float(cpar.get("counterpart.pos.z", 0.0)) + z_dock
    ov["ctrl.target.pos.z"] = ctrl["target.pos.z"]
    if "ctrl.yaw" not in p.rig:
        ctrl["yaw"] = yaw_dock
        ov["ctrl.yaw"] = yaw_dock
    d_standoff = top - z_dock + RIG_CLEARANCE
    q = _stand_off_q(
        tuple(sorted((k, v) for k, v in ctrl.items() if k not in ("d_standoff", "T1"))), d_standoff
    )
    ov["ctrl.d_standoff"] = d_standoff
    ov["ctrl.T1"] = 0.0
    for i, v in enumerate(q):
        ov[f"ctrl.q0.a{i + 1}"] = v
        ov[f"arm.q0.a{i + 1}"] = v
    return ov


_RIG_RECORD = [
    "contact.rel.pos.x",
    "contact.rel.pos.y",
    "contact.rel.pos.z",
    "contact.rel.yaw",
    "contact.rel.tilt",
    "contact.contact.wrench.fx",
    "contact.contact.wrench.fy",
    "contact.contact.wrench.fz",
    "contact.contact.count",
    "contact.hall.b",
    "contact.docked",
    "contact.lateral_error",
    "contact.seat_depth",
    "contact.chassis.offset.x",
    "contact.chassis.offset.y",
    "contact.chassis.offset.yaw",
    "contact.chassis.stuck",
]


def run_rig_trial(
    design: GuideRingDesign,
    dx: float,
    dy: float,
    yaw: float = 0.0,
    p: TrialParams = TrialParams(),
    record: bool = False,
):
    """One trial of the rig model (:func:`run_trial`)."""
    from ..cosim.simulate import simulate

    res = simulate(
        rig_scenario(p), overrides=rig_overrides(design, dx, dy, yaw, p), record=_RIG_RECORD
    )
    f = res.final
    lat, depth = f["contact.lateral_error"], f["contact.seat_depth"]
    docked = bool(f["contact.docked"] > 0.5)
    fxyz = np.stack([res.signals[f"contact.contact.wrench.f{c}"] for c in "xyz"])
    fmax = float(np.max(np.linalg.norm(fxyz, axis=0))) if fxyz.size else 0.0
    outcome = classify(docked, lat, depth, math.hypot(dx, dy), design.H, p)
    out = TrialResult(
        outcome,
        outcome == "success",
        docked,
        lat,
        depth,
        f["contact.rel.yaw"],
        f["contact.rel.tilt"],
        float(res.time[-1]) if len(res.time) else 0.0,
        fmax,
    )
    if record:
        names = ("t",) + tuple(n.removeprefix("contact.") for n in _RIG_RECORD)
        data = np.column_stack([res.time] + [res.signals[n] for n in _RIG_RECORD])
        return out, {"names": names, "data": data}
    return out


def mount_trial_units(design: GuideRingDesign, dx: float, dy: float, yaw: float, p: TrialParams):
    """The lumped-mount trial's contact and approach units, set up and initialised at
    t = 0 with the approach's mount outputs copied into the contact unit; returns
    ``(contact, approach, approach indices, contact indices)`` of the mount signals."""
    u = ContactUnit("contact")
    a = ApproachUnit("approach")
    z0 = design.H + 2.0e-3 if math.isnan(p.z0) else p.z0
    u.setup({**design_parameters(design), "counterpart": p.variant, **dict(p.contact)})
    a.setup(
        {"dx": dx, "dy": dy, "yaw": yaw, "z0": z0, "speed": p.speed, "overtravel": p.overtravel}
    )
    a.initialize(0.0)
    ia = [a.index_of(n) for n in _MOUNT]
    iu = [u.index_of(n) for n in _MOUNT]
    for i, j in zip(ia, iu):
        u.v[j] = a.v[i]
    u.initialize(0.0)
    return u, a, ia, iu


def run_trial(
    design: GuideRingDesign,
    dx: float,
    dy: float,
    yaw: float = 0.0,
    p: TrialParams = TrialParams(),
    record: bool = False,
):
    """Run one trial; returns a :class:`TrialResult` (and the time series if ``record``).
    ``p.model`` selects the rig co-simulation or the lumped-mount model."""
    if p.model == "rig":
        return run_rig_trial(design, dx, dy, yaw, p, record)
    if p.model != "mount":
        raise ValueError(f"TrialParams.model: 'rig' or 'mount', got {p.model!r}")
    u, a, ia, iu = mount_trial_units(design, dx, dy, yaw, p)
    va, vu = a.v, u.v
    i_fz = [u.index_of("contact.wrench." + c) for c in ("fx", "fy", "fz")]
    n = int(round(p.duration / p.step))
    t = 0.0
    fmax = 0.0
    rec: list[list[float]] = []
    names = (
        "rel.pos.x",
        "rel.pos.y",
        "rel.pos.z",
        "rel.yaw",
        "rel.tilt",
        "contact.wrench.fx",
        "contact.wrench.fy",
        "contact.wrench.fz",
        "contact.count",
        "hall.b",
        "docked",
    )
    i_rec = [u.index_of(nm) for nm in names]
    for k in range(n):
        for i, j in zip(ia, iu):  # approach outputs at t -> contact inputs
            vu[j] = va[i]
        if u.do_step(t, p.step) is False:
            log.warning("contact unit discarded a step at t = %.3f s", t)
            break
        a.do_step(t, p.step)
        t = (k + 1) * p.step
        f = math.sqrt(sum(vu[i] ** 2 for i in i_fz))
        fmax = max(fmax, f)
        if record:
            rec.append([t] + [float(vu[i]) for i in i_rec])
        if p.stop_at_rest and u.model.sleeping and not any(va[i] for i in ia[7:]):
            break
    lat = u.get_value("lateral_error")
    depth = u.get_value("seat_depth")
    docked = bool(u.get_value("docked"))
    outcome = classify(docked, lat, depth, math.hypot(dx, dy), design.H, p)
    res = TrialResult(
        outcome,
        outcome == "success",
        docked,
        lat,
        depth,
        u.get_value("rel.yaw"),
        u.get_value("rel.tilt"),
        t,
        fmax,
    )
    if record:
        return res, {"names": ("t",) + names, "data": np.array(rec)}
    return res


# ----------------------------------------------------------------- boundaries
@dataclass(frozen=True)
class BoundaryResult:
    """Simulated success boundary: ``radius[k]`` [m] along ``angles[k]`` [rad]."""

    angles: np.ndarray
    radius: np.ndarray
    trials: int
    outcomes: dict[str, int]  # outcome counts over all trials

    @property
    def inscribed_radius(self) -> float:
        return float(np.min(self.radius))

    @property
    def angle_of_min(self) -> float:
        return float(self.angles[int(np.argmin(self.radius))])


def _search_1d(
    ok: Callable[[float], tuple[bool, str]], start: float, step: float, upper: float, tol: float
) -> tuple[float, int, list[str]]:
    """First failure along a line: scan from ``start`` by ``step`` (halving inwards if the
    start already fails), then bisect to ``tol``. Returns (boundary, trials, outcomes)."""
    outcomes: list[str] = []
    n = 0
    lo, hi = 0.0, None
    x = start
    # inwards until a success (or give up at tol)
    while x > tol:
        s, o = ok(x)
        n += 1
        outcomes.append(o)
        if s:
            lo = x
            break
        hi = x
        x *= 0.5
    if hi is None:
        x = lo + step
        while x <= upper + 1e-12:
            s, o = ok(x)
            n += 1
            outcomes.append(o)
            if not s:
                hi = x
                break
            lo = x
            x += step
        if hi is None:
            return upper, n, outcomes
    while hi - lo > tol:
        mid = 0.5 * (lo + hi)
        s, o = ok(mid)
        n += 1
        outcomes.append(o)
        if s:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi), n, outcomes


def _ray_job(args):
    design, ang, yaw, p, start, step, upper, tol = args

    def ok(r):
        res = run_trial(design, r * math.cos(ang), r * math.sin(ang), yaw, p)
        return res.success, res.outcome

    return _search_1d(ok, start, step, upper, tol)


def _map(fn, jobs, n_jobs: int):
    if n_jobs <= 1:
        return [fn(j) for j in jobs]
    with ProcessPoolExecutor(max_workers=n_jobs) as ex:
        return list(ex.map(fn, jobs, chunksize=max(1, len(jobs) // (4 * n_jobs))))


def success_boundary(
    design: GuideRingDesign = TABLE_III,
    p: TrialParams = TrialParams(),
    rays: int = 72,
    yaw: float = 0.0,
    tol: float = 0.25e-3,
    scan_step: float = 2.5e-3,
    n_jobs: int = 1,
    only=None,
    start_fraction: float = 0.6,
) -> BoundaryResult:
    """Simulated success boundary along ``rays`` equally spaced directions (``only``:
    the indices of the rays to search, all by default); each ray's scan starts at
    ``start_fraction`` times the closed-form radius."""
    closed = design.r_a if p.variant == "passive" else design.r_b
    upper = 1.2 * design.R_o
    angles = np.arange(rays) * 2 * math.pi / rays
    if only is not None:
        angles = angles[np.asarray(only, dtype=int)]
    jobs = [
        (design, float(a), yaw, p, start_fraction * closed, scan_step, upper, tol) for a in angles
    ]
    out = _map(_ray_job, jobs, n_jobs)
    radius = np.array([o[0] for o in out])
    counts: dict[str, int] = {}
    for o in out:
        for name in o[2]:
            counts[name] = counts.get(name, 0) + 1
    return BoundaryResult(angles, radius, int(sum(o[1] for o in out)), counts)


def _yaw_job(args):
    design, dx, dy, p, tol = args

    def ok(y):
        res = run_trial(design, dx, dy, y, p)
        return res.success, res.outcome

    return _search_1d(ok, math.radians(6.0), math.radians(3.0), math.radians(45.0), tol)


def yaw_tolerance(
    design: GuideRingDesign = TABLE_III,
    p: TrialParams = TrialParams(),
    dx: float = 0.0,
    dy: float = 0.0,
    tol: float = math.radians(0.25),
) -> tuple[float, int]:
    """Largest yaw [rad] (positive; the design is mirror-symmetric) that still docks at the
    offset (dx, dy); returns (yaw, trials)."""
    b, n, _ = _yaw_job((design, dx, dy, p, tol))
    return b, n


def yaw_tolerance_vs_offset(
    design: GuideRingDesign = TABLE_III,
    p: TrialParams = TrialParams(),
    offsets=(0.0, 5e-3, 10e-3, 15e-3, 20e-3, 25e-3),
    angle: float = 0.0,
    tol: float = math.radians(0.5),
    n_jobs: int = 1,
) -> tuple[np.ndarray, np.ndarray, int]:
    """Rotational tolerance [rad] at lateral offsets [m] along ``angle`` [rad]."""
    jobs = [(design, r * math.cos(angle), r * math.sin(angle), p, tol) for r in offsets]
    out = _map(_yaw_job, jobs, n_jobs)
    return np.asarray(offsets, float), np.array([o[0] for o in out]), int(sum(o[1] for o in out))


def trial_params_with(p: TrialParams, **contact: Any) -> TrialParams:
    """``p`` with extra contact-unit parameters merged in."""
    return replace(p, contact={**dict(p.contact), **contact})


def as_dict(p: TrialParams) -> dict[str, Any]:
    d = asdict(p)
    d["contact"] = dict(p.contact)
    d["rig"] = dict(p.rig)
    return d
