"""Error study of the vision module over an envelope of relative poses and lighting.

Every case places the module at ``T_G^E = [R_x(pi) R_a(tilt), (dx, dy, d)]`` in front of
the end effector (``d`` the distance along ``z_E`` from the docking face, ``(dx, dy)`` the
lateral offset, ``R_a`` a tilt of the module about its own ``x`` or ``y`` axis), with the
end effector itself at a random pose ``T_E^W`` (so that eq (5) is exercised with a
non-trivial arm pose). One stereo frame is rendered with independent sensor noise
(generator seeded from ``(seed, case index)``) and estimated four ways: camera C1
alone, camera C2 alone (``cv2.solvePnP`` IPPE-square chained by eq (5)), fused (the
joint refinement of ``fusion.py`` with the apparent marker scale) and, for comparison,
the joint refinement with the marker scale held at 1 (``fused_fixed_scale``).

Errors: position ``|p_est - p_true|`` of the module-frame origin [m]; orientation the
angle of ``R_est^T R_true`` [rad]. "single" pools every single-camera estimate of both
cameras. A frame that gives no estimate is counted as *not detected*, not as an error.

Envelope below 2 mm: a distance belongs to it when, for every lateral offset and tilt of
the grid with the LED on, the frame is valid and the error is below 2 mm (the maximum,
not a percentile, over the repeats). For "single" every single-camera estimate that
exists must be below 2 mm and at least one camera must see the marker; "single_C1"
and "single_C2" require that camera to see it. ``max_distance_m`` is the largest distance such that
every distance of the grid up to it, from the smallest, belongs to the envelope.
"""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass, field

import numpy as np

from .camera import d405_rig
from .lighting import Lighting
from .pipeline import VisionSystem
from .scene import MarkerSpec, Module, Scene
from .sensor import SensorParams
from .transforms import make_T, rot_x, rot_y, rotation_angle, rotvec_to_R

__all__ = ["StudyConfig", "default_config", "full_config", "run_study", "summarize", "plot_study"]

log = logging.getLogger(__name__)

THRESHOLD = 2e-3  # [m], the paper's "error in visual recognition remains below 2 mm"


@dataclass(frozen=True)
class StudyConfig:
    """Grid of the study. Lengths [m], tilts [deg] with their axis ("x" or "y")."""

    distances: tuple[float, ...] = tuple(np.round(np.arange(0.10, 0.501, 0.05), 3))
    laterals: tuple[tuple[float, float], ...] = ((0.0, 0.0), (0.04, 0.0), (0.0, 0.04))
    tilts: tuple[tuple[float, str], ...] = (
        (0.0, "x"),
        (15.0, "x"),
        (30.0, "x"),
        (15.0, "y"),
        (30.0, "y"),
    )
    led: tuple[bool, ...] = (True, False)
    ambient_lux: tuple[float, ...] = (0.0,)
    repeats: int = 2
    marker_size: float = 0.04
    baseline: float = 0.14
    seed: int = 0
    sensor: SensorParams = field(default_factory=SensorParams)

    @property
    def n_cases(self) -> int:
        return (
            len(self.distances)
            * len(self.laterals)
            * len(self.tilts)
            * len(self.led)
            * len(self.ambient_lux)
            * self.repeats
        )


def default_config(seed: int = 0) -> StudyConfig:
    """The default study (540 frames, well under a minute)."""
    return StudyConfig(seed=seed)


def full_config(seed: int = 0) -> StudyConfig:
    """The bigger study behind ``--full`` (17 distances, 5 offsets, 9 tilts, dim ambient)."""
    return StudyConfig(
        distances=tuple(np.round(np.arange(0.10, 0.501, 0.025), 3)),
        laterals=((0.0, 0.0), (0.04, 0.0), (0.0, 0.04), (0.08, 0.0), (0.03, 0.03)),
        tilts=(
            (0.0, "x"),
            (10.0, "x"),
            (20.0, "x"),
            (30.0, "x"),
            (10.0, "y"),
            (20.0, "y"),
            (30.0, "y"),
            (20.0, "xy"),
            (30.0, "xy"),
        ),
        led=(True, False),
        ambient_lux=(0.0, 5.0),
        repeats=3,
        seed=seed,
    )


def _tilt_R(deg: float, axis: str) -> np.ndarray:
    a = np.radians(deg)
    if axis == "x":
        return rot_x(a)
    if axis == "y":
        return rot_y(a)
    return rotvec_to_R(np.array([1.0, 1.0, 0.0]) / np.sqrt(2.0) * a)


def _random_T_E_W(rng: np.random.Generator) -> np.ndarray:
    return make_T(rotvec_to_R(rng.normal(0.0, 0.6, 3)), rng.uniform(-0.5, 0.5, 3))


def run_study(cfg: StudyConfig, progress=None) -> dict:
    """Run every case; returns ``{"config": ..., "records": [...], "wall_time_s": ...}``."""
    rig = d405_rig(baseline=cfg.baseline)
    vision = VisionSystem(rig, cfg.sensor)
    marker = MarkerSpec(size=cfg.marker_size)
    records = []
    t_start = time.perf_counter()
    t_frames = 0.0
    cpu_frames = 0.0
    idx = 0
    for d in cfg.distances:
        for lat in cfg.laterals:
            for tilt, axis in cfg.tilts:
                for led in cfg.led:
                    for amb in cfg.ambient_lux:
                        for rep in range(cfg.repeats):
                            rng = np.random.default_rng([cfg.seed, idx])
                            idx += 1
                            T_E_W = _random_T_E_W(rng)
                            T_G_E = make_T(rot_x(np.pi) @ _tilt_R(tilt, axis), [lat[0], lat[1], d])
                            T_G_W = T_E_W @ T_G_E
                            scene = Scene(
                                (Module("m", T_G_W, (marker,)),),
                                Lighting(led_on=led, ambient_lux=amb),
                            )
                            t0, c0 = time.perf_counter(), time.process_time()
                            fr = vision.observe(T_E_W, scene, "m", rng, compare_fixed_scale=True)
                            t_frames += time.perf_counter() - t0
                            cpu_frames += time.process_time() - c0
                            rec = dict(
                                distance=float(d),
                                dx=float(lat[0]),
                                dy=float(lat[1]),
                                tilt_deg=float(tilt),
                                tilt_axis=axis,
                                led=bool(led),
                                ambient_lux=float(amb),
                                repeat=rep,
                                valid=fr.valid,
                                detected=list(fr.detected),
                            )
                            rec["fused_pos"], rec["fused_rot"] = _errors(
                                fr.fused if fr.valid else None, T_G_W
                            )
                            rec["single_pos"], rec["single_rot"] = zip(
                                *[_errors(s, T_G_W) for s in fr.single]
                            )
                            fx = fr.fused_fixed_scale
                            rec["fixed_pos"], rec["fixed_rot"] = _errors(
                                fx if fx is not None and fx.rms_px <= vision.max_rms_px else None,
                                T_G_W,
                            )
                            rec["scale"] = fr.fused.scale if fr.valid else None
                            rec["fused_sigma_z"] = (
                                float(fr.fused.position_sigma[2]) if fr.valid else None
                            )
                            rec["exposure_s"] = [im.exposure.time_s for im in fr.images]
                            records.append(rec)
                            if progress is not None:
                                progress(idx, cfg.n_cases)
    wall = time.perf_counter() - t_start
    return dict(
        config=cfg,
        records=records,
        wall_time_s=wall,
        frame_time_s=t_frames,
        frame_cpu_time_s=cpu_frames,
    )


def _errors(est, T_G_W):
    if est is None:
        return None, None
    return (
        float(np.linalg.norm(est.T_G_W[:3, 3] - T_G_W[:3, 3])),
        rotation_angle(est.T_G_W[:3, :3], T_G_W[:3, :3]),
    )


def _stats(pos: list[float], rot: list[float]) -> dict:
    if not pos:
        return dict(
            n=0,
            mean_mm=None,
            p95_mm=None,
            max_mm=None,
            rot_mean_deg=None,
            rot_p95_deg=None,
            rot_max_deg=None,
        )
    p = np.asarray(pos) * 1e3
    r = np.degrees(np.asarray(rot))
    return dict(
        n=int(p.size),
        mean_mm=float(p.mean()),
        p95_mm=float(np.percentile(p, 95)),
        max_mm=float(p.max()),
        rot_mean_deg=float(r.mean()),
        rot_p95_deg=float(np.percentile(r, 95)),
        rot_max_deg=float(r.max()),
    )


def _envelope(records, key: str, distances) -> dict:
    """Distances at which every LED-on case is valid with error < 2 mm (module docstring)."""
    ok_by_d = {}
    by_tilt: dict[str, dict[float, bool]] = {}
    for d in distances:
        cases = [r for r in records if r["led"] and r["distance"] == d]
        ok = []
        for r in cases:
            if key == "fused":
                good = r["valid"] and r["fused_pos"] < THRESHOLD
            elif key == "single":
                errs = [e for e in r["single_pos"] if e is not None]
                good = bool(errs) and all(e < THRESHOLD for e in errs)
            else:  # "C1" or "C2": that camera alone
                e = r["single_pos"][int(key[1]) - 1]
                good = e is not None and e < THRESHOLD
            ok.append(good)
            tk = f"{r['tilt_deg']:g}" + ("" if r["tilt_deg"] == 0 else r["tilt_axis"])
            by_tilt.setdefault(tk, {})
            by_tilt[tk][d] = by_tilt[tk].get(d, True) and good
        ok_by_d[d] = bool(cases) and all(ok)

    def max_run(flags: dict[float, bool]):
        best = None
        for d in sorted(flags):
            if not flags[d]:
                break
            best = d
        return best

    return dict(
        distances_m=[float(d) for d in sorted(ok_by_d) if ok_by_d[d]],
        max_distance_m=max_run(ok_by_d),
        max_distance_m_by_tilt={k: max_run(v) for k, v in by_tilt.items()},
    )


def summarize(result: dict) -> dict:
    """The JSON summary of a study (``oisi-verif vision-study --json``)."""
    cfg: StudyConfig = result["config"]
    recs = result["records"]
    lit = [r for r in recs if r["led"]]
    dark = [r for r in recs if not r["led"]]

    def fused_lists(rs):
        return (
            [r["fused_pos"] for r in rs if r["valid"]],
            [r["fused_rot"] for r in rs if r["valid"]],
        )

    def single_lists(rs, cams=(0, 1)):
        pos, rot = [], []
        for r in rs:
            for k in cams:
                if r["single_pos"][k] is not None:
                    pos.append(r["single_pos"][k])
                    rot.append(r["single_rot"][k])
        return pos, rot

    by_distance = []
    for d in cfg.distances:
        rs = [r for r in lit if r["distance"] == d]
        f = _stats(*fused_lists(rs))
        s = _stats(*single_lists(rs))
        sig = [r["fused_sigma_z"] for r in rs if r["valid"]]
        by_distance.append(
            dict(
                distance_m=float(d),
                cases=len(rs),
                detection_rate=float(np.mean([r["valid"] for r in rs])) if rs else None,
                fused=f,
                single=s,
                fused_sigma_z_mm=float(np.mean(sig) * 1e3) if sig else None,
            )
        )
    n_frames = len(recs)
    summary = dict(
        cases=n_frames,
        cases_led_on=len(lit),
        cases_led_off=len(dark),
        fused=_stats(*fused_lists(lit)),
        fused_fixed_scale=_stats(
            [r["fixed_pos"] for r in lit if r["fixed_pos"] is not None],
            [r["fixed_rot"] for r in lit if r["fixed_pos"] is not None],
        ),
        single=_stats(*single_lists(lit)),
        single_by_camera={
            "C1": _stats(*single_lists(lit, (0,))),
            "C2": _stats(*single_lists(lit, (1,))),
        },
        detection_rate={
            "led_on": float(np.mean([r["valid"] for r in lit])) if lit else None,
            "led_off": float(np.mean([r["valid"] for r in dark])) if dark else None,
        },
        detection_rate_by_ambient_lux={
            f"{a:g}": {
                k: (float(np.mean(v)) if v else None)
                for k, v in (
                    ("led_on", [r["valid"] for r in lit if r["ambient_lux"] == a]),
                    ("led_off", [r["valid"] for r in dark if r["ambient_lux"] == a]),
                )
            }
            for a in cfg.ambient_lux
        },
        envelope_below_2mm={
            "criterion": "every LED-on case at that distance (all lateral offsets and tilts "
            "of the grid, every repeat) gives a valid estimate with position "
            "error < 2 mm",
            "fused": _envelope(recs, "fused", cfg.distances),
            "single": _envelope(recs, "single", cfg.distances),
            "single_C1": _envelope(recs, "C1", cfg.distances),
            "single_C2": _envelope(recs, "C2", cfg.distances),
        },
        by_distance=by_distance,
        # stereo frames (render + detect + PnP + both joint fits) per second of wall
        # time, and per second of this process's CPU time (one dedicated core)
        frames_per_second=n_frames / result["frame_time_s"] if result["frame_time_s"] else None,
        frames_per_second_cpu=(
            n_frames / result["frame_cpu_time_s"] if result.get("frame_cpu_time_s") else None
        ),
        wall_time_s=result["wall_time_s"],
        grid=dict(
            distances_m=[float(d) for d in cfg.distances],
            laterals_m=[list(map(float, l)) for l in cfg.laterals],
            tilts_deg=[[float(t), a] for t, a in cfg.tilts],
            led=list(cfg.led),
            ambient_lux=list(cfg.ambient_lux),
            repeats=cfg.repeats,
            marker_size_m=cfg.marker_size,
            baseline_m=cfg.baseline,
            seed=cfg.seed,
        ),
    )
    return summary


def plot_study(summary: dict, path: str) -> None:
    """Position error against distance, fused and single camera, with the 2 mm line."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows = [r for r in summary["by_distance"] if r["fused"]["n"]]
    d = [r["distance_m"] for r in rows]
    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(11, 4.2))
    for key, colour, label in (
        ("fused", "C0", "fused (joint LM, both cameras)"),
        ("single", "C3", "single camera (IPPE-square)"),
    ):
        rs = [r for r in rows if r[key]["n"]]
        dd = [r["distance_m"] for r in rs]
        ax.plot(dd, [r[key]["mean_mm"] for r in rs], "-o", color=colour, label=f"{label}, mean")
        ax.plot(dd, [r[key]["p95_mm"] for r in rs], "--", color=colour, label="p95")
        ax.plot(dd, [r[key]["max_mm"] for r in rs], ":", color=colour, label="max")
        ax2.plot(dd, [r[key]["rot_mean_deg"] for r in rs], "-o", color=colour, label=label)
        ax2.plot(dd, [r[key]["rot_max_deg"] for r in rs], ":", color=colour)
    ax.axhline(2.0, color="k", lw=0.8)
    ax.text(d[-1], 2.1, "2 mm (paper)", fontsize=8, ha="right")
    ax.set_yscale("log")
    ax.set_xlabel("distance d [m]")
    ax.set_ylabel("position error [mm]")
    ax.set_title("Module position error, LED on, dark")
    ax.legend(fontsize=7, loc="upper left")
    ax2.set_yscale("log")
    ax2.set_xlabel("distance d [m]")
    ax2.set_ylabel("orientation error [deg] (mean, max dotted)")
    ax2.set_title("Orientation error")
    ax2.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
