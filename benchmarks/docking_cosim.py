"""The full docking co-simulation (arm + F/T sensor + controller + contact): speed, step
convergence, and the compliant-vs-impedance comparison of the paper's Fig. 12.

    python benchmarks/docking_cosim.py bench                 # real-time factor (one core)
    python benchmarks/docking_cosim.py convergence [--held]  # base step and contact substep halved
    python benchmarks/docking_cosim.py calibrate [--jobs 2]  # impedance K_lat on peak F_x, then
                                                             # the F_z reduction predicted
    python benchmarks/docking_cosim.py study [--jobs 2]      # grid of X, Y, yaw errors
    python benchmarks/docking_cosim.py fig12                 # Fig. 12-like plots, 10 mm X

Scenarios: scenarios/dock_compliant.yml and scenarios/dock_impedance.yml (identical
except for the controller). Metrics are the scenarios' own (evaluated by the verification
layer's metric functions). Results and figures: docs/arm-and-control.md,
docs/figures/docking-*.png; ``--out FILE.json`` keeps the numbers.
"""

from __future__ import annotations

import argparse
import copy
import itertools
import json
import math
import sys
import time
from collections import Counter
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from oisi_verif.cosim.scenario import load_scenario  # noqa: E402
from oisi_verif.cosim.simulate import prepare, simulate  # noqa: E402
from oisi_verif.verification.metrics import evaluate_scenario_metrics  # noqa: E402
from oisi_verif.verification.runner import metric_signals  # noqa: E402

SCENARIOS = {c: ROOT / "scenarios" / f"dock_{c}.yml" for c in ("compliant", "impedance")}
FIGS = ROOT / "docs" / "figures"


def _with_step(raw: dict, step: float, coupling: bool = True, substep: float | None = None) -> dict:
    """A copy of a scenario mapping with another base step for the arm and the contact
    (sensor, controller and monitor keep their 1 kHz through their ``period``) and the
    contact's internal substep (default min(step, 0.5 ms)); ``coupling = False`` removes
    the mount stiffness/damping connections (the arm then holds the contact's wrench over
    its step: explicit coupling)."""
    raw = copy.deepcopy(raw)
    sysm = raw["system"]
    sysm["step"] = step
    sysm["units"]["contact"]["parameters"]["substep"] = (
        min(step, 5e-4) if substep is None else substep
    )
    if not coupling:
        sysm["connections"] = [
            c
            for c in sysm["connections"]
            if not c["to"].startswith(("arm.wrench_ext.stiffness", "arm.wrench_ext.damping"))
        ]
    return raw


def run_case(
    ctrl: str,
    overrides: dict | None = None,
    step: float | None = None,
    coupling: bool = True,
    record_extra=(),
    substep: float | None = None,
) -> dict:
    """One run: metrics (the scenario's), run info and the time series for plots."""
    scn = load_scenario(SCENARIOS[ctrl])
    if step is not None or not coupling or substep is not None:
        raw = _with_step(scn.raw, step or float(scn.raw["system"]["step"]), coupling, substep)
        scn = load_scenario(raw, source=str(SCENARIOS[ctrl]), base_dir=ROOT / "scenarios")
    t0, c0 = time.perf_counter(), time.process_time()
    res = simulate(
        scn,
        overrides=overrides,
        extra_record=list(dict.fromkeys(metric_signals(scn) + list(record_extra))),
    )
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    from oisi_verif.cosim.scenario import apply_overrides

    metrics = evaluate_scenario_metrics(apply_overrides(scn, overrides), res)
    return {
        "ctrl": ctrl,
        "overrides": overrides or {},
        "metrics": metrics,
        "sim_time_s": res.info.t_end,
        "wall_s": wall,
        "cpu_s": cpu,
        "stopped_by": res.info.stopped_by,
        "series": {k: res.signals[k].tolist() for k in record_extra},
        "time": res.time.tolist() if record_extra else [],
    }


# ----------------------------------------------------------------- benchmark
def _timed_run(path, wrap=False, noop=False, stop_time=None, execution="python"):
    """One run from a fresh master: (RunInfo, CPU s, per-unit time and step counts).
    ``wrap``: time every unit's do_step (adds ~0.5 us per call; Python execution);
    ``noop``: every unit's do_step a no-op (the master's own cost: transfers and
    recording; give ``stop_time``, since the stop rule cannot fire)."""
    scn, master, _ = prepare(path, stop_time=stop_time, execution=execution)
    master.initialize()
    acc, cnt = Counter(), Counter()
    for name, e in master.system.entries.items():
        f = e.unit.do_step
        if noop:
            e.unit.do_step = lambda t, h: True
        elif wrap:

            def timed(t, h, f=f, name=name):
                t0 = time.perf_counter()
                r = f(t, h)
                acc[name] += time.perf_counter() - t0
                cnt[name] += 1
                return r

            e.unit.do_step = timed
    master._compile()
    c0 = time.process_time()
    info = master.run()
    return info, time.process_time() - c0, acc, cnt


def _compiled_split(path) -> tuple[dict, float, int]:
    """One compiled run with every stage of the tick timed (blocks, Python hooks, the
    step's fallbacks to Python); returns ({stage: us per tick}, total us per tick, ticks).
    The timers add about 0.2 us per stage."""
    scn, master, _ = prepare(path, execution="compiled")
    master.initialize()
    master._setup_compiled()
    ct = master.compiled
    acc = Counter()
    pc = time.perf_counter

    def timed(f, key):
        def g(*a):
            t0 = pc()
            r = f(*a)
            acc[key] += pc() - t0
            return r

        return g

    plan = []
    for kind, a, b, c in ct.plan:
        if kind == 0:
            plan.append((0, timed(a, "block [" + c[0][3] + "]"), b, c))
        else:
            plan.append(
                (kind, a, timed(b, f"{a.name}.{'prepare' if kind == 1 else 'finish'} (Python)"), c)
            )
    ct.plan = plan
    ct.hoisted_plan = [
        (m, timed(p, f"{m.name}.prepare (Python, tick start)"), j) for m, p, j in ct.hoisted_plan
    ]
    ct._fallback = timed(ct._fallback, "fallbacks to do_step (Python)")
    t0 = pc()
    info = master.run()
    total = pc() - t0
    n = info.ticks
    return ({k: round(1e6 * v / n, 2) for k, v in acc.most_common()}, round(1e6 * total / n, 1), n)


def bench(args) -> dict:
    """Real-time factor of each docking scenario on one core, in the Python and the
    compiled execution side by side (the same scenarios, bit-identical results): CPU time
    of the plain run (median of ``--repeat``, runs alternating between the executions,
    after a warm-up run of each that compiles/loads the numba kernels and the compiled
    blocks); then, for the Python execution, one run with every unit timed and the master
    alone (units as no-ops: transfers and recording), and for the compiled execution one
    run with every stage of the tick timed."""
    out = {}
    for ctrl, path in SCENARIOS.items():
        for ex in ("python", "compiled"):
            simulate(path, stop_time=0.05, execution=ex)  # warm-up: compile/load
        cpus = {"python": [], "compiled": []}
        for _ in range(args.repeat):
            for ex in cpus:
                info, cpu, _, _ = _timed_run(path, execution=ex)
                cpus[ex].append(cpu)
        res = {}
        for ex, runs in cpus.items():
            cpu = float(np.median(runs))
            res[ex] = {
                "cpu_s": round(cpu, 3),
                "cpu_runs_s": [round(c, 3) for c in runs],
                "real_time_factor": round(info.t_end / cpu, 2),
                "us_per_tick": round(1e6 * cpu / info.ticks, 1),
            }
        _, _, acc, cnt = _timed_run(path, wrap=True)
        _, cpu_master, _, _ = _timed_run(path, noop=True, stop_time=info.t_end)
        n_ticks = max(cnt.values())
        res["python"]["units"] = {
            n: {"s": round(v, 3), "us_per_step": round(1e6 * v / cnt[n], 1), "steps": cnt[n]}
            for n, v in acc.most_common()
        }
        res["python"]["master_alone_us_per_tick"] = round(1e6 * cpu_master / n_ticks, 1)
        split, total, _ = _compiled_split(path)
        res["compiled"]["stages_us_per_tick"] = split
        res["compiled"]["timed_run_us_per_tick"] = total
        out[ctrl] = {
            "sim_time_s": info.t_end,
            "ticks": info.ticks,
            "stopped_by": info.stopped_by,
            **res,
            "speed_up": round(res["python"]["cpu_s"] / res["compiled"]["cpu_s"], 2),
        }
        print(
            f"{ctrl}: simulated {info.t_end:.3f} s ({info.ticks} ticks of 1 ms), stopped "
            f"by {info.stopped_by}"
        )
        for ex in ("python", "compiled"):
            r = res[ex]
            print(
                f"  {ex:9s} {r['cpu_s']:.3f} s CPU (median of {args.repeat}: "
                f"{', '.join(f'{c:.3f}' for c in r['cpu_runs_s'])}): "
                f"{r['real_time_factor']:.2f} x real time, {r['us_per_tick']:.1f} us per tick"
            )
        print(f"  compiled / python: {out[ctrl]['speed_up']:.2f} x faster")
        print("  python execution, per unit (timed run):")
        for n, u in res["python"]["units"].items():
            print(f"    {n:8s} {u['us_per_step']:7.1f} us/step")
        print(
            f"    master alone (units as no-ops): {res['python']['master_alone_us_per_tick']:.1f}"
            " us/tick"
        )
        print(f"  compiled execution, per stage (timed run, {total:.1f} us/tick):")
        for k, v in split.items():
            print(f"    {k:44s} {v:6.2f} us/tick")
        print(
            f"    {'the rest (master loop, recording, stop rule)':44s} "
            f"{total - sum(split.values()):6.2f} us/tick"
        )
    return out


# --------------------------------------------------------------- convergence
#: (base step, contact substep) [s]: the scenarios' (1 ms, 0.5 ms), then both halved twice
CONV_STEPS = ((1e-3, 5e-4), (5e-4, 2.5e-4), (2.5e-4, 1.25e-4))
#: signals recorded to locate the event behind the peak |F_z|
PEAK_SIGNALS = ("ft.F_r_world.fz", "contact.seat_depth", "mon.in_contact", "contact.docked")


def peak_event(r) -> dict:
    """When and where the run's peak |F_z| happens (in the metric's window: from the first
    contact to the stop), and what the interface was doing: a *first touch* (within the
    50 ms impact window), a *seating* (the interface below the Hall flag's 0.5 mm) or *on
    the guide*; ``drop_speed_mm_s``: the fastest descent towards the seat in the 50 ms
    before the peak."""
    t = np.asarray(r["time"])
    s = {k: np.asarray(v) for k, v in r["series"].items()}
    w = np.flatnonzero(s["mon.in_contact"] > 0.5)
    if not w.size:
        return {"event": "no contact"}
    i = w[np.argmax(np.abs(s["ft.F_r_world.fz"][w]))]
    t_c = t[w[0]]
    dk = np.flatnonzero(s["contact.docked"] > 0.5)
    z = s["contact.seat_depth"]
    j = np.flatnonzero((t >= t[i] - 0.05) & (t <= t[i]))
    v = np.diff(z[j]) / np.diff(t[j]) if j.size > 1 else np.zeros(1)
    event = "first touch" if t[i] - t_c <= 0.05 else "seating" if z[i] <= 0.5e-3 else "on the guide"
    return {
        "t_from_contact_s": round(float(t[i] - t_c), 4),
        "t_from_docked_s": round(float(t[i] - t[dk[0]]), 4) if dk.size else None,
        "seat_depth_mm": round(1e3 * float(z[i]), 4),
        "drop_speed_mm_s": round(-1e3 * float(v.min()), 1),
        "event": event,
    }


def convergence(args) -> dict:
    """The nominal 10 mm X case with the base step and the contact substep halved
    together (1 / 0.5 ms, the scenarios', then 0.5 / 0.25 and 0.25 / 0.125 ms), arm
    coupled implicitly to the contact mount (the scenarios) and, with ``--held``, holding
    the mount wrench over its step (explicit): does peak |F_z| change by less than 2 % on
    the first halving, for both controllers, and which event makes the peak? ``--klat``
    runs the impedance controller at another lateral stiffness than its scenario's."""
    out = []
    for step, sub in CONV_STEPS:
        for coupling in (True, False) if args.held else (True,):
            row = {"step_s": step, "substep_s": sub, "coupling": "implicit" if coupling else "held"}
            for ctrl in SCENARIOS:
                try:
                    ov = (
                        {"ctrl.K_lat": args.klat}
                        if ctrl == "impedance" and args.klat is not None
                        else None
                    )
                    r = run_case(
                        ctrl,
                        ov,
                        step=step,
                        substep=sub,
                        coupling=coupling,
                        record_extra=PEAK_SIGNALS,
                    )
                    row[ctrl] = r["metrics"]
                    row[ctrl + "_peak"] = peak_event(r)
                    row[ctrl + "_cpu_s"] = round(r["cpu_s"], 2)
                except Exception as exc:  # an unstable coupling shows up as an error
                    row[ctrl] = {"error": str(exc).splitlines()[0][:160]}
            out.append(row)
            _print_conv(row)
    impl = [r for r in out if r["coupling"] == "implicit"]
    check = {}
    for ctrl in SCENARIOS:
        peaks = [r[ctrl].get("peak_fz_N", math.nan) for r in impl]
        changes = [abs(a - b) / max(abs(a), abs(b)) * 100.0 for a, b in zip(peaks, peaks[1:])]
        check[ctrl] = {
            "peak_fz_N": peaks,
            "change_percent": changes,
            "converged": bool(changes and changes[0] < 2.0),
        }
        print(
            f"{ctrl}: peak |F_z| {', '.join(f'{p:.2f}' for p in peaks)} N; change on "
            f"halving {', '.join(f'{c:.2f} %' for c in changes)} -> "
            f"{'converged' if check[ctrl]['converged'] else 'NOT converged'} (< 2 % on "
            "the first halving)"
        )
    return {"convergence": out, "check": check}


def _print_conv(row):
    def fmt(m, ev):
        if "error" in m:
            return "ERROR " + m["error"][:60]
        return (
            f"Fz {m['peak_fz_N']:7.2f} (imp {m['peak_fz_impact_N']:5.2f}, qs "
            f"{m['peak_fz_quasi_static_N']:6.2f}) Fx {m['peak_fx_N']:5.2f} seat "
            f"{m['time_to_seat_s']:.3f} s; peak: {ev['event']} at "
            f"{ev['t_from_contact_s']:.3f} s, z {ev['seat_depth_mm']:.3f} mm"
        )

    print(
        f"h = {row['step_s'] * 1e3:5.3f} / {row['substep_s'] * 1e3:6.4f} ms "
        f"{row['coupling']:8s} | compliant {fmt(row['compliant'], row.get('compliant_peak'))}"
        f" | impedance {fmt(row['impedance'], row.get('impedance_peak'))}"
    )


# ---------------------------------------------------------------- calibration
#: KUKA's Cartesian translational stiffness range [N/m] (REFERENCES.md)
K_RANGE = (0.0, 5000.0)
#: the paper's "comparable" peak F_x (Sec. V-C) read as within 25 % of the compliant run's:
#: assumed (the paper gives no number; 10-50 % would all read as "comparable")
FX_TOLERANCE = 0.25
#: the reduction's dependence on the calibrated parameter (docs figure)
SWEEP_K = (250.0, 375.0, 500.0, 750.0, 1000.0, 1500.0, 2000.0)
RED_KEYS = ("peak_fz_N", "peak_fz_impact_N", "peak_fz_quasi_static_N")


def _impedance_at(k: float) -> dict:
    """One impedance run at the 10 mm X error with lateral stiffness ``k`` [N/m]."""
    r = run_case("impedance", {"ctrl.K_lat": float(k)})
    return {"K_lat": float(k), "metrics": r["metrics"], "cpu_s": round(r["cpu_s"], 2)}


def _reductions(comp: dict, imp: dict) -> dict:
    return {k: (1.0 - comp[k] / imp[k]) if imp[k] > 0 else math.nan for k in RED_KEYS}


def calibrate_cmd(args) -> dict:
    """Calibrate the impedance controller's lateral stiffness K_lat on the first observable
    of the paper's Fig. 12 (peak |F_x| of the impedance run within 25 % of the compliant
    run's, 10 mm X error, the scenarios' 1 ms step), by bisection on the ratio over KUKA's
    0-5000 N/m (:func:`oisi_verif.control.calibration.calibrate`); then *predict* the
    second observable, the reduction of peak |F_z|, at the calibrated value and at the
    edges of the tolerance band; and sweep K_lat over 250-2000 N/m for the docs figure.
    The 20 % figure is not used anywhere in the search."""
    from oisi_verif.control.calibration import calibrate

    comp = run_case("compliant")["metrics"]
    fx_c = comp["peak_fx_N"]
    print(
        f"compliant: peak |F_x| {fx_c:.3f} N, peak |F_z| {comp['peak_fz_N']:.3f} N, "
        f"seated {int(comp['seated'])}"
    )

    def evaluate(k):
        m = _impedance_at(k)["metrics"]
        print(
            f"  K_lat {k:9.3f} N/m: peak F_x {m['peak_fx_N']:7.3f} N (ratio "
            f"{m['peak_fx_N'] / fx_c:6.3f}), peak F_z {m['peak_fz_N']:7.3f} N, seated "
            f"{int(m['seated'])}"
        )
        return m["peak_fx_N"] / fx_c, m

    cal = calibrate(
        evaluate,
        *K_RANGE,
        parameter="K_lat",
        target=1.0,
        tolerance=FX_TOLERANCE,
        x_tol=(K_RANGE[1] - K_RANGE[0]) / 1024,
    )
    pred = {}
    for name, k in (
        ("calibrated", cal.value),
        ("band_low", cal.band[0]),
        ("band_high", cal.band[1]),
    ):
        m = cal.at(k).data
        pred[name] = {
            "K_lat": k,
            "fx_ratio": m["peak_fx_N"] / fx_c,
            "impedance": m,
            "reduction": _reductions(comp, m),
        }
    in_band = [e for e in cal.evaluations if cal.band[0] <= e.x <= cal.band[1]]
    red_band = [_reductions(comp, e.data)["peak_fz_N"] for e in in_band]
    pred["over_band"] = {
        "evaluations": len(in_band),
        "reduction_min": min(red_band),
        "reduction_max": max(red_band),
    }
    p = pred["calibrated"]
    print(
        "crossings of ratio 1: "
        + ", ".join(f"{x:.6g} N/m ({'rising' if d > 0 else 'falling'})" for x, d in cal.crossings)
    )
    print(
        f"calibrated K_lat = {cal.value:.6g} N/m (F_x ratio {cal.ratio:.3f}; accepted "
        f"{cal.accepted}; ratio monotonic over the evaluations {cal.monotonic}); band "
        f"within {100 * FX_TOLERANCE:.0f} %: {cal.band[0]:.6g} - {cal.band[1]:.6g} N/m "
        f"(censored {cal.band_censored})"
    )
    print(
        f"predicted reduction of peak |F_z|: {100 * p['reduction']['peak_fz_N']:.1f} % "
        f"(band {100 * pred['band_low']['reduction']['peak_fz_N']:.1f} to "
        f"{100 * pred['band_high']['reduction']['peak_fz_N']:.1f} %); quasi-static "
        f"{100 * p['reduction']['peak_fz_quasi_static_N']:.1f} %, impact "
        f"{100 * p['reduction']['peak_fz_impact_N']:.1f} %; over the "
        f"{len(in_band)} evaluations in the band {100 * min(red_band):.1f} to "
        f"{100 * max(red_band):.1f} %; paper: about 20 %"
    )
    done = {e.x: e.data for e in cal.evaluations}
    todo = [k for k in SWEEP_K if k not in done]
    with ProcessPoolExecutor(max_workers=args.jobs) as ex:
        for r in ex.map(_impedance_at, todo):
            done[r["K_lat"]] = r["metrics"]
    sweep = [
        {
            "K_lat": k,
            "impedance": m,
            "fx_ratio": m["peak_fx_N"] / fx_c,
            "reduction": _reductions(comp, m),
        }
        for k, m in sorted(done.items())
    ]
    for r in sweep:
        if 250.0 <= r["K_lat"] <= 2000.0:
            print(
                f"  K_lat {r['K_lat']:9.3f}: F_x ratio {r['fx_ratio']:6.3f}, reduction of "
                f"peak |F_z| {100 * r['reduction']['peak_fz_N']:6.1f} % (quasi-static "
                f"{100 * r['reduction']['peak_fz_quasi_static_N']:6.1f} %), impedance "
                f"F_z {r['impedance']['peak_fz_N']:7.2f} N, seated "
                f"{int(r['impedance']['seated'])}"
            )
    res = {
        "compliant": comp,
        "calibration": {
            "parameter": "K_lat",
            "value": cal.value,
            "ratio": cal.ratio,
            "target": cal.target,
            "tolerance": cal.tolerance,
            "range": list(K_RANGE),
            "x_tol": cal.x_tol,
            "accepted": cal.accepted,
            "monotonic": cal.monotonic,
            "crossings": [list(c) for c in cal.crossings],
            "band": list(cal.band),
            "band_censored": list(cal.band_censored),
            "evaluations": [
                {"K_lat": e.x, "fx_ratio": e.ratio, "impedance": dict(e.data)}
                for e in cal.evaluations
            ],
        },
        "prediction": pred,
        "sweep": sweep,
    }
    if args.plot:
        _plot_reduction_vs_klat(res, FIGS / "docking-reduction-vs-klat.png")
    return res


def _plot_reduction_vs_klat(res, path):
    """Reduction of peak |F_z| against K_lat (log axis: the sweep 250-2000 N/m and the
    calibration's evaluations above 0), with the F_x ratio the calibration used."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows = [r for r in res["sweep"] if 0.0 < r["K_lat"] <= 2000.0]
    cal = res["calibration"]
    k = [r["K_lat"] for r in rows]
    fig, ax = plt.subplots(figsize=(8.5, 4.8))
    ax.semilogx(
        k,
        [100 * r["reduction"]["peak_fz_N"] for r in rows],
        "o-",
        label="reduction of peak |F_z| (the prediction)",
    )
    ax.semilogx(
        k,
        [100 * r["reduction"]["peak_fz_quasi_static_N"] for r in rows],
        "s--",
        ms=4,
        label="reduction of the quasi-static peak |F_z| (50 ms mean)",
    )
    ax.axhline(20.0, color="k", ls=":", lw=1, label="paper: about 20 % (not used)")
    ax.axhline(0.0, color="k", lw=0.5)
    ax.axvspan(
        max(cal["band"][0], k[0]),
        cal["band"][1],
        color="tab:green",
        alpha=0.15,
        label=f"peak |F_x| within {100 * cal['tolerance']:.0f} % (calibration band)",
    )
    ax.axvline(
        cal["value"], color="tab:green", lw=1.2, label=f"calibrated K_lat = {cal['value']:.4g} N/m"
    )
    ax.set_xlabel(
        "impedance lateral stiffness K_lat [N/m] (10 mm X error; axial 2000 N/m, "
        "200 N m/rad, zeta 0.7)",
        fontsize=8,
    )
    ax.set_ylabel("1 - peak(compliant) / peak(impedance) [%]")
    ax.set_ylim(-250, 100)
    ax2 = ax.twinx()
    ax2.semilogx(
        k,
        [r["fx_ratio"] for r in rows],
        "^:",
        color="tab:red",
        ms=4,
        label="peak |F_x| impedance / compliant (the calibration's observable)",
    )
    ax2.axhspan(1.0 - cal["tolerance"], 1.0 + cal["tolerance"], color="tab:red", alpha=0.08)
    ax2.set_ylabel("peak |F_x| ratio", color="tab:red")
    ax2.set_ylim(0, 13)
    h1, l1 = ax.get_legend_handles_labels()
    h2, l2 = ax2.get_legend_handles_labels()
    ax.legend(h1 + h2, l1 + l2, fontsize=7, loc="upper left")
    ax.grid(True, alpha=0.3, which="both")
    ax.set_title(
        "Docking at a 10 mm X error: the F_z reduction predicted against K_lat "
        "(preliminary contact model)",
        fontsize=9,
    )
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    print(f"wrote {path}")


# --------------------------------------------------------------------- study
def _pair(point):
    x, y, yaw, extra = point
    ov = {
        "ctrl.pose_error.x": x * 1e-3,
        "ctrl.pose_error.y": y * 1e-3,
        "ctrl.pose_error_yaw": math.radians(yaw),
        **extra,
    }
    res = {
        "x_error_mm": x,
        "y_error_mm": y,
        "yaw_error_deg": yaw,
        **{k: v for k, v in extra.items()},
    }
    for ctrl in SCENARIOS:
        ovc = {k: v for k, v in ov.items() if not k.startswith("imp.")}
        if ctrl == "impedance":
            ovc.update(
                {k.replace("imp.", "ctrl."): v for k, v in ov.items() if k.startswith("imp.")}
            )
        r = run_case(ctrl, ovc)
        res[ctrl] = r["metrics"]
        res[ctrl + "_cpu_s"] = round(r["cpu_s"], 2)
    c, i = res["compliant"], res["impedance"]
    for key in ("peak_fz_N", "peak_fz_impact_N", "peak_fz_quasi_static_N", "peak_fx_N"):
        res["reduction_" + key] = 1.0 - c[key] / i[key] if i[key] > 0 else math.nan
    return res


def study(args) -> dict:
    """Both controllers over a grid of pose errors (X, Y in mm, yaw in deg): the paper's
    'repeated experiments under various position and orientation errors'."""
    pts = [(x, y, w, {}) for x, y, w in itertools.product((-10, 0, 10), (-10, 0, 10), (-5, 0, 5))]
    pts += [(x, 0, 0, {}) for x in (5, 15, 20)]
    # sensitivity at the nominal 10 mm X error (gains unchanged): friction (the impedance's
    # lateral stiffness has its own study: ``calibrate``)
    pts += [(10, 0, 0, {"contact.mu": mu}) for mu in (0.1, 0.3)]
    with ProcessPoolExecutor(max_workers=args.jobs) as ex:
        rows = list(ex.map(_pair, pts))
    for r in rows:
        c, i = r["compliant"], r["impedance"]
        extra = {k: v for k, v in r.items() if "." in k}
        print(
            f"x {r['x_error_mm']:4} y {r['y_error_mm']:4} yaw {r['yaw_error_deg']:3} "
            f"{extra or ''} | comp Fz {c['peak_fz_N']:6.2f} qs {c['peak_fz_quasi_static_N']:6.2f}"
            f" Fx {c['peak_fx_N']:5.2f} seated {int(c['seated'])} | imp Fz "
            f"{i['peak_fz_N']:6.2f} qs {i['peak_fz_quasi_static_N']:6.2f} Fx "
            f"{i['peak_fx_N']:5.2f} seated {int(i['seated'])} | reduction "
            f"{100 * r['reduction_peak_fz_N']:5.1f} %"
        )
    summary = summarize(rows)
    print(json.dumps(summary, indent=2))
    if args.plot:
        _plot_sensitivity(rows, FIGS / "docking-sensitivity.png")
        _plot_study(rows, FIGS / "docking-reduction.png")
    return {"study": rows, "summary": summary}


def summarize(rows) -> dict:
    """Counts and reductions over the grid points (sensitivity rows excluded). A point
    where the impedance run barely touched the guide (peak |F_z| <= 1 N: zero error, the
    lobes interleave) has no meaningful reduction and is left out of the statistics;
    points where either controller did not seat (failed pairs) are reported apart."""
    grid = [r for r in rows if not any("." in k for k in r)]
    touched = [r for r in grid if r["impedance"]["peak_fz_N"] > 1.0]
    both = [r for r in touched if r["compliant"]["seated"] and r["impedance"]["seated"]]

    def stats(rs, key):
        a = np.array([r[key] for r in rs])
        return (
            {"mean": float(a.mean()), "min": float(a.min()), "max": float(a.max())}
            if a.size
            else None
        )

    return {
        "points": len(grid),
        "with_contact": len(touched),
        "compliant_seated": sum(int(r["compliant"]["seated"]) for r in grid),
        "impedance_seated": sum(int(r["impedance"]["seated"]) for r in grid),
        "both_seated_with_contact": len(both),
        "reduction_peak_fz_both_seated": stats(both, "reduction_peak_fz_N"),
        "reduction_quasi_static_both_seated": stats(both, "reduction_peak_fz_quasi_static_N"),
        "reduction_impact_both_seated": stats(both, "reduction_peak_fz_impact_N"),
    }


def _plot_study(rows, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    grid = [r for r in rows if not any("." in k for k in r)]
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.2))
    lab = [f"{r['x_error_mm']},{r['y_error_mm']},{r['yaw_error_deg']}" for r in grid]
    xs = np.arange(len(grid))
    ax[0].bar(
        xs - 0.2,
        [r["impedance"]["peak_fz_N"] for r in grid],
        0.4,
        label="impedance",
        color=["tab:blue" if r["impedance"]["seated"] else "lightsteelblue" for r in grid],
    )
    ax[0].bar(
        xs + 0.2,
        [r["compliant"]["peak_fz_N"] for r in grid],
        0.4,
        label="compliant",
        color=["tab:orange" if r["compliant"]["seated"] else "navajowhite" for r in grid],
    )
    ax[0].set_title("pale: did not seat before the 12 s limit", fontsize=9)
    ax[0].set_xticks(xs, lab, rotation=90, fontsize=7)
    ax[0].set_ylabel("peak |F_z| [N]")
    ax[0].set_xlabel("pose error x [mm], y [mm], yaw [deg]")
    ax[0].legend()
    ok = [bool(r["impedance"]["seated"] and r["compliant"]["seated"]) for r in grid]
    red = [
        100 * r["reduction_peak_fz_N"] if o and r["impedance"]["peak_fz_N"] > 1.0 else 0.0
        for r, o in zip(grid, ok)
    ]
    ax[1].bar(xs, red, color="tab:green")
    bad = [x for x, o in zip(xs, ok) if not o]
    if bad:  # a failed pair has no reduction (OISI-006's rule)
        ax[1].plot(
            bad,
            [0.0] * len(bad),
            "x",
            color="tab:red",
            ms=8,
            label="failed pair: a run did not seat (no reduction)",
        )
    ax[1].axhline(20.0, color="k", ls="--", lw=1, label="paper: ~20 %")
    ax[1].set_xticks(xs, lab, rotation=90, fontsize=7)
    ax[1].set_ylabel("1 - peak_fz(compliant) / peak_fz(impedance) [%]")
    ax[1].legend()
    for a in ax:
        a.grid(True, axis="y", alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    print(f"wrote {path}")


def _plot_sensitivity(rows, path):
    """Peak and quasi-static |F_z| of both controllers along the X error (Y = yaw = 0),
    and the reduction against friction at 10 mm X."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    line = sorted(
        (
            r
            for r in rows
            if r["y_error_mm"] == 0
            and r["yaw_error_deg"] == 0
            and not any("." in k for k in r)
            and r["x_error_mm"] >= 0
        ),
        key=lambda r: r["x_error_mm"],
    )
    nominal = [r for r in line if r["x_error_mm"] == 10]
    mus = sorted(((r["contact.mu"], r) for r in rows if "contact.mu" in r), key=lambda m: m[0]) + (
        [(0.2, nominal[0])] if nominal else []
    )
    mus.sort(key=lambda m: m[0])
    fig, ax = plt.subplots(1, 2, figsize=(11, 4))
    x = [r["x_error_mm"] for r in line]
    for c, mk in (("impedance", "o-"), ("compliant", "s-")):
        ax[0].plot(x, [r[c]["peak_fz_N"] for r in line], mk, label=c + " peak")
        ax[0].plot(
            x,
            [r[c]["peak_fz_quasi_static_N"] for r in line],
            mk[0] + "--",
            label=c + " quasi-static",
        )
    ax[0].set_xlabel("X pose error [mm]")
    ax[0].set_ylabel("|F_z| [N]")
    ax[0].legend(fontsize=8)
    ax[1].plot(
        [m for m, _ in mus],
        [100 * r["reduction_peak_fz_N"] for _, r in mus],
        "o-",
        label="reduction of peak |F_z|",
    )
    ax[1].axhline(20.0, color="k", ls="--", lw=1, label="paper: ~20 %")
    ax[1].set_xlabel("friction coefficient mu (10 mm X error)")
    ax[1].set_ylabel("1 - peak_fz(compliant)/peak_fz(impedance) [%]")
    ax[1].legend(fontsize=8)
    for a in ax:
        a.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    print(f"wrote {path}")


# --------------------------------------------------------------------- fig 12
def fig12(args) -> dict:
    """F_x and F_z against time for both controllers at the 10 mm X error (Fig. 12 b, c)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    sig = [
        "ft.F_r_world.fx",
        "ft.F_r_world.fz",
        "mon.F_qs.fz",
        "contact.rel.pos.x",
        "contact.rel.pos.z",
        "mon.in_contact",
    ]
    runs = {c: run_case(c, record_extra=sig) for c in SCENARIOS}
    fig, ax = plt.subplots(3, 1, figsize=(8, 9), sharex=True)
    colour = {"compliant": "tab:blue", "impedance": "tab:orange"}
    for c, r in runs.items():
        t = np.asarray(r["time"])
        s = {k: np.asarray(v) for k, v in r["series"].items()}
        t_c = t[np.argmax(s["mon.in_contact"] > 0.5)]
        tt = t - t_c
        col = colour[c]
        ax[0].plot(tt, s["ft.F_r_world.fx"], color=col, label=c)
        ax[1].plot(tt, s["ft.F_r_world.fz"], color=col, label=c)
        ax[1].plot(
            tt,
            s["mon.F_qs.fz"],
            color="k" if c == "impedance" else "tab:cyan",
            ls="--",
            lw=0.8,
            label=c + " (50 ms mean: quasi-static)",
        )
        ax[2].plot(tt, 1e3 * s["contact.rel.pos.x"], color=col, label=c + " x")
        ax[2].plot(tt, 1e3 * s["contact.rel.pos.z"], color=col, ls="--", label=c + " z")
    ax[0].set_ylabel("F_x [N] (F/T sensor, processed)")
    ax[1].set_ylabel("F_z [N]")
    ax[2].set_ylabel("active from seated [mm]")
    ax[2].set_ylim(-1, 15)
    ax[2].set_xlabel("time from first contact [s]")
    ax[0].set_xlim(-0.5, None)
    for a in ax:
        a.grid(True, alpha=0.3)
        a.legend(fontsize=8)
    fig.suptitle("Docking at a 10 mm X pose error (cf. paper Fig. 12 b, c)")
    fig.tight_layout()
    path = FIGS / "docking-fig12.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    print(f"wrote {path}")
    for c, r in runs.items():
        print(c, json.dumps(r["metrics"]))
    return {c: r["metrics"] for c, r in runs.items()}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("what", choices=("bench", "convergence", "calibrate", "study", "fig12"))
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--repeat", type=int, default=3, help="bench: plain runs (median)")
    ap.add_argument("--no-plot", dest="plot", action="store_false")
    ap.add_argument(
        "--held", action="store_true", help="convergence: also the explicit (held-wrench) coupling"
    )
    ap.add_argument(
        "--klat",
        type=float,
        default=None,
        help="convergence: the impedance's K_lat [N/m] instead of the scenario's",
    )
    ap.add_argument("--out", default=None, help="write the numbers to this JSON file")
    a = ap.parse_args(argv)
    res = {
        "bench": bench,
        "convergence": convergence,
        "calibrate": calibrate_cmd,
        "study": study,
        "fig12": fig12,
    }[a.what](a)
    if a.out:
        Path(a.out).write_text(json.dumps(res, indent=1, default=float))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
