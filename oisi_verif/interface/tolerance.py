"""Docking-trial tolerance mapping (paper section V-A, Fig. 10).

A trial is the paper's test with the arm replaced by its stand-in: the active interface
on a compliant mount (``oisi.interface.contact``) is carried by the mount motion of
``oisi.interface.approach`` -- lateral offset and yaw held, straight approach along -Z
from ``z0`` above the seat to ``overtravel`` below it -- against the fixed passive ring
or lightweight plate. The two units are stepped directly in a Python loop with a fixed
communication step (``TrialParams.step``); the engine runs the same pair from
``scenarios/interface_docking_trial.yml``.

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
from concurrent.futures import ProcessPoolExecutor
from dataclasses import asdict, dataclass, field, replace
from typing import Any, Callable, Mapping

import numpy as np

from .design import TABLE_III, GuideRingDesign
from .units import ApproachUnit, ContactUnit

log = logging.getLogger(__name__)

__all__ = ["TrialParams", "TrialResult", "run_trial", "classify", "BoundaryResult",
           "success_boundary", "yaw_tolerance", "yaw_tolerance_vs_offset", "design_parameters"]

_MOUNT = (["mount.pos." + c for c in "xyz"] + ["mount.quat." + c for c in "wxyz"]
          + ["mount.twist." + c for c in ("vx", "vy", "vz", "wx", "wy", "wz")])


@dataclass(frozen=True)
class TrialParams:
    """One docking trial (SI). ``contact`` holds extra parameters of the contact unit
    (``mu``, ``substep``, ``k_lat``, ...). ``z0`` defaults to H + 2 mm (nan)."""

    variant: str = "passive"
    z0: float = float("nan")
    speed: float = 0.03
    overtravel: float = 6.0e-3
    duration: float = 2.0
    step: float = 0.01
    lateral_tol: float = 0.5e-3
    depth_tol: float = 0.5e-3
    stop_at_rest: bool = True
    contact: Mapping[str, Any] = field(default_factory=dict)


@dataclass(frozen=True)
class TrialResult:
    outcome: str
    success: bool
    docked: bool
    lateral_error: float      # [m]
    seat_depth: float         # [m]
    yaw: float                # [rad], residual
    tilt: float               # [rad]
    t_end: float              # [s]
    max_force: float          # [N], largest |contact force| seen


def design_parameters(design: GuideRingDesign) -> dict[str, float]:
    return {"R_o": design.R_o, "R_i": design.R_i, "H": design.H, "h": design.h,
            "beta": design.beta}


def classify(docked: bool, lateral: float, depth: float, lateral0: float, H: float,
             p: TrialParams) -> str:
    """Outcome name from the final state (see the module docstring)."""
    if docked and lateral < p.lateral_tol and abs(depth) < p.depth_tol:
        return "success"
    if lateral > lateral0 + 1.0e-3:
        return "slid_off"
    if depth > 0.5 * H:
        return "stalled"
    return "jammed"


def run_trial(design: GuideRingDesign, dx: float, dy: float, yaw: float = 0.0,
              p: TrialParams = TrialParams(), record: bool = False):
    """Run one trial; returns a :class:`TrialResult` (and the time series if ``record``)."""
    u = ContactUnit("contact")
    a = ApproachUnit("approach")
    z0 = design.H + 2.0e-3 if math.isnan(p.z0) else p.z0
    u.setup({**design_parameters(design), "counterpart": p.variant, **dict(p.contact)})
    a.setup({"dx": dx, "dy": dy, "yaw": yaw, "z0": z0, "speed": p.speed,
             "overtravel": p.overtravel})
    a.initialize(0.0)
    ia = [a.index_of(n) for n in _MOUNT]
    iu = [u.index_of(n) for n in _MOUNT]
    va, vu = a.v, u.v
    for i, j in zip(ia, iu):
        vu[j] = va[i]
    u.initialize(0.0)
    i_fz = [u.index_of("contact.wrench." + c) for c in ("fx", "fy", "fz")]
    n = int(round(p.duration / p.step))
    t = 0.0
    fmax = 0.0
    rec: list[list[float]] = []
    names = ("rel.pos.x", "rel.pos.y", "rel.pos.z", "rel.yaw", "rel.tilt", "contact.wrench.fx",
             "contact.wrench.fy", "contact.wrench.fz", "contact.count", "hall.b", "docked")
    i_rec = [u.index_of(nm) for nm in names]
    for k in range(n):
        for i, j in zip(ia, iu):            # approach outputs at t -> contact inputs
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
    res = TrialResult(outcome, outcome == "success", docked, lat, depth,
                      u.get_value("rel.yaw"), u.get_value("rel.tilt"), t, fmax)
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
    outcomes: dict[str, int]          # outcome counts over all trials

    @property
    def inscribed_radius(self) -> float:
        return float(np.min(self.radius))

    @property
    def angle_of_min(self) -> float:
        return float(self.angles[int(np.argmin(self.radius))])


def _search_1d(ok: Callable[[float], tuple[bool, str]], start: float, step: float,
               upper: float, tol: float) -> tuple[float, int, list[str]]:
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


def success_boundary(design: GuideRingDesign = TABLE_III, p: TrialParams = TrialParams(),
                     rays: int = 72, yaw: float = 0.0, tol: float = 0.25e-3,
                     scan_step: float = 2.5e-3, n_jobs: int = 1) -> BoundaryResult:
    """Simulated success boundary along ``rays`` equally spaced directions."""
    closed = design.r_a if p.variant == "passive" else design.r_b
    upper = 1.2 * design.R_o
    angles = np.arange(rays) * 2 * math.pi / rays
    jobs = [(design, float(a), yaw, p, 0.6 * closed, scan_step, upper, tol) for a in angles]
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


def yaw_tolerance(design: GuideRingDesign = TABLE_III, p: TrialParams = TrialParams(),
                  dx: float = 0.0, dy: float = 0.0, tol: float = math.radians(0.25)
                  ) -> tuple[float, int]:
    """Largest yaw [rad] (positive; the design is mirror-symmetric) that still docks at the
    offset (dx, dy); returns (yaw, trials)."""
    b, n, _ = _yaw_job((design, dx, dy, p, tol))
    return b, n


def yaw_tolerance_vs_offset(design: GuideRingDesign = TABLE_III,
                            p: TrialParams = TrialParams(), offsets=(0.0, 5e-3, 10e-3, 15e-3,
                                                                     20e-3, 25e-3),
                            angle: float = 0.0, tol: float = math.radians(0.5),
                            n_jobs: int = 1) -> tuple[np.ndarray, np.ndarray, int]:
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
    return d
