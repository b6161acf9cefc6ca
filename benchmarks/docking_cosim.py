"""The full docking co-simulation (arm + F/T sensor + controller + contact): speed, step
convergence, and the compliant-vs-impedance comparison of the paper's Fig. 12.

    python benchmarks/docking_cosim.py bench                 # real-time factor (one core)
    python benchmarks/docking_cosim.py convergence           # base step, implicit vs held coupling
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


def _with_step(raw: dict, step: float, coupling: bool = True) -> dict:
    """A copy of a scenario mapping with another base step for the arm and the contact
    (sensor, controller and monitor keep their 1 kHz through their ``period``);
    ``coupling = False`` removes the mount stiffness/damping connections (the arm then
    holds the contact's wrench over its step: explicit coupling)."""
    raw = copy.deepcopy(raw)
    sysm = raw["system"]
    sysm["step"] = step
    sysm["units"]["contact"]["parameters"]["substep"] = min(step, 5e-4)
    if not coupling:
        sysm["connections"] = [c for c in sysm["connections"]
                               if not c["to"].startswith(("arm.wrench_ext.stiffness",
                                                          "arm.wrench_ext.damping"))]
    return raw


def run_case(ctrl: str, overrides: dict | None = None, step: float | None = None,
             coupling: bool = True, record_extra=()) -> dict:
    """One run: metrics (the scenario's), run info and the time series for plots."""
    scn = load_scenario(SCENARIOS[ctrl])
    if step is not None or not coupling:
        raw = _with_step(scn.raw, step or float(scn.raw["system"]["step"]), coupling)
        scn = load_scenario(raw, source=str(SCENARIOS[ctrl]), base_dir=ROOT / "scenarios")
    t0, c0 = time.perf_counter(), time.process_time()
    res = simulate(scn, overrides=overrides,
                   extra_record=list(dict.fromkeys(metric_signals(scn) + list(record_extra))))
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    from oisi_verif.cosim.scenario import apply_overrides
    metrics = evaluate_scenario_metrics(apply_overrides(scn, overrides), res)
    return {"ctrl": ctrl, "overrides": overrides or {}, "metrics": metrics,
            "sim_time_s": res.info.t_end, "wall_s": wall, "cpu_s": cpu,
            "stopped_by": res.info.stopped_by,
            "series": {k: res.signals[k].tolist() for k in record_extra},
            "time": res.time.tolist() if record_extra else []}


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
            plan.append((kind, a, timed(b, f"{a.name}.{'prepare' if kind == 1 else 'finish'}"
                                        " (Python)"), c))
    ct.plan = plan
    ct.hoisted_plan = [(m, timed(p, f"{m.name}.prepare (Python, tick start)"), j)
                       for m, p, j in ct.hoisted_plan]
    ct._fallback = timed(ct._fallback, "fallbacks to do_step (Python)")
    t0 = pc()
    info = master.run()
    total = pc() - t0
    n = info.ticks
    return ({k: round(1e6 * v / n, 2) for k, v in acc.most_common()},
            round(1e6 * total / n, 1), n)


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
            simulate(path, stop_time=0.05, execution=ex)   # warm-up: compile/load
        cpus = {"python": [], "compiled": []}
        for _ in range(args.repeat):
            for ex in cpus:
                info, cpu, _, _ = _timed_run(path, execution=ex)
                cpus[ex].append(cpu)
        res = {}
        for ex, runs in cpus.items():
            cpu = float(np.median(runs))
            res[ex] = {"cpu_s": round(cpu, 3), "cpu_runs_s": [round(c, 3) for c in runs],
                       "real_time_factor": round(info.t_end / cpu, 2),
                       "us_per_tick": round(1e6 * cpu / info.ticks, 1)}
        _, _, acc, cnt = _timed_run(path, wrap=True)
        _, cpu_master, _, _ = _timed_run(path, noop=True, stop_time=info.t_end)
        n_ticks = max(cnt.values())
        res["python"]["units"] = {n: {"s": round(v, 3), "us_per_step": round(1e6 * v / cnt[n], 1),
                                      "steps": cnt[n]} for n, v in acc.most_common()}
        res["python"]["master_alone_us_per_tick"] = round(1e6 * cpu_master / n_ticks, 1)
        split, total, _ = _compiled_split(path)
        res["compiled"]["stages_us_per_tick"] = split
        res["compiled"]["timed_run_us_per_tick"] = total
        out[ctrl] = {"sim_time_s": info.t_end, "ticks": info.ticks,
                     "stopped_by": info.stopped_by, **res,
                     "speed_up": round(res["python"]["cpu_s"] / res["compiled"]["cpu_s"], 2)}
        print(f"{ctrl}: simulated {info.t_end:.3f} s ({info.ticks} ticks of 1 ms), stopped "
              f"by {info.stopped_by}")
        for ex in ("python", "compiled"):
            r = res[ex]
            print(f"  {ex:9s} {r['cpu_s']:.3f} s CPU (median of {args.repeat}: "
                  f"{', '.join(f'{c:.3f}' for c in r['cpu_runs_s'])}): "
                  f"{r['real_time_factor']:.2f} x real time, {r['us_per_tick']:.1f} us per tick")
        print(f"  compiled / python: {out[ctrl]['speed_up']:.2f} x faster")
        print("  python execution, per unit (timed run):")
        for n, u in res["python"]["units"].items():
            print(f"    {n:8s} {u['us_per_step']:7.1f} us/step")
        print(f"    master alone (units as no-ops): {res['python']['master_alone_us_per_tick']:.1f}"
              " us/tick")
        print(f"  compiled execution, per stage (timed run, {total:.1f} us/tick):")
        for k, v in split.items():
            print(f"    {k:44s} {v:6.2f} us/tick")
        print(f"    {'the rest (master loop, recording, stop rule)':44s} "
              f"{total - sum(split.values()):6.2f} us/tick")
    return out


# --------------------------------------------------------------- convergence
def convergence(args) -> dict:
    """Nominal 10 mm X case at base steps 1, 0.5, 0.25, 0.125 ms, with the arm coupled to
    the contact mount implicitly (the scenarios) or holding the mount wrench over its
    step (explicit): does the answer depend on the step, and what does the coupling do?"""
    out = []
    for step in (1e-3, 5e-4, 2.5e-4, 1.25e-4):
        for coupling in (True, False):
            row = {"step_s": step, "coupling": "implicit" if coupling else "held"}
            for ctrl in SCENARIOS:
                try:
                    r = run_case(ctrl, step=step, coupling=coupling)
                    row[ctrl] = r["metrics"]
                    row[ctrl + "_cpu_s"] = r["cpu_s"]
                except Exception as exc:  # an unstable coupling shows up as an error
                    row[ctrl] = {"error": str(exc).splitlines()[0][:160]}
            out.append(row)
            _print_conv(row)
    return {"convergence": out}


def _print_conv(row):
    def fmt(m):
        if "error" in m:
            return "ERROR " + m["error"][:60]
        return (f"Fz {m['peak_fz_N']:6.2f} (imp {m['peak_fz_impact_N']:5.2f}, qs "
                f"{m['peak_fz_quasi_static_N']:5.2f}) Fx {m['peak_fx_N']:5.2f} dock "
                f"{m['time_to_dock_s']:.3f} s")
    print(f"h = {row['step_s'] * 1e3:6.3f} ms {row['coupling']:8s} | compliant "
          f"{fmt(row['compliant'])} | impedance {fmt(row['impedance'])}")


# --------------------------------------------------------------------- study
def _pair(point):
    x, y, yaw, extra = point
    ov = {"ctrl.pose_error.x": x * 1e-3, "ctrl.pose_error.y": y * 1e-3,
          "ctrl.pose_error_yaw": math.radians(yaw), **extra}
    res = {"x_error_mm": x, "y_error_mm": y, "yaw_error_deg": yaw, **{
        k: v for k, v in extra.items()}}
    for ctrl in SCENARIOS:
        ovc = {k: v for k, v in ov.items() if not k.startswith("imp.")}
        if ctrl == "impedance":
            ovc.update({k.replace("imp.", "ctrl."): v for k, v in ov.items()
                        if k.startswith("imp.")})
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
    pts = [(x, y, w, {}) for x, y, w in itertools.product((-10, 0, 10), (-10, 0, 10),
                                                         (-5, 0, 5))]
    pts += [(x, 0, 0, {}) for x in (5, 15, 20)]
    # sensitivities at the nominal 10 mm X error (gains unchanged): friction, and the
    # impedance's lateral stiffness (KUKA lets it be set per axis)
    pts += [(10, 0, 0, {"contact.mu": mu}) for mu in (0.1, 0.3)]
    pts += [(10, 0, 0, {"imp.K_lat": k}) for k in (250.0, 500.0, 1000.0)]
    with ProcessPoolExecutor(max_workers=args.jobs) as ex:
        rows = list(ex.map(_pair, pts))
    for r in rows:
        c, i = r["compliant"], r["impedance"]
        extra = {k: v for k, v in r.items() if "." in k}
        print(f"x {r['x_error_mm']:4} y {r['y_error_mm']:4} yaw {r['yaw_error_deg']:3} "
              f"{extra or ''} | comp Fz {c['peak_fz_N']:6.2f} qs {c['peak_fz_quasi_static_N']:6.2f}"
              f" Fx {c['peak_fx_N']:5.2f} dock {int(c['docked'])} | imp Fz {i['peak_fz_N']:6.2f}"
              f" qs {i['peak_fz_quasi_static_N']:6.2f} Fx {i['peak_fx_N']:5.2f} dock "
              f"{int(i['docked'])} | reduction {100 * r['reduction_peak_fz_N']:5.1f} %")
    summary = summarize(rows)
    print(json.dumps(summary, indent=2))
    if args.plot:
        _plot_sensitivity(rows, FIGS / "docking-sensitivity.png")
        _plot_study(rows, FIGS / "docking-reduction.png")
    return {"study": rows, "summary": summary}


def summarize(rows) -> dict:
    """Counts and reductions over the grid points (sensitivity rows excluded). A point
    where neither controller touched the guide (zero error: the lobes interleave and the
    Hall sensor trips before any contact) has no reduction and is left out of the
    statistics; points where the impedance controller did not dock are reported apart."""
    grid = [r for r in rows if not any("." in k for k in r)]
    touched = [r for r in grid if r["impedance"]["peak_fz_N"] > 1.0]
    both = [r for r in touched if r["compliant"]["docked"] and r["impedance"]["docked"]]

    def stats(rs, key):
        a = np.array([r[key] for r in rs])
        return ({"mean": float(a.mean()), "min": float(a.min()), "max": float(a.max())}
                if a.size else None)
    return {"points": len(grid), "with_contact": len(touched),
            "compliant_docked": sum(int(r["compliant"]["docked"]) for r in grid),
            "impedance_docked": sum(int(r["impedance"]["docked"]) for r in grid),
            "both_docked_with_contact": len(both),
            "reduction_peak_fz_both_docked": stats(both, "reduction_peak_fz_N"),
            "reduction_peak_fz_all_with_contact": stats(touched, "reduction_peak_fz_N"),
            "reduction_quasi_static_both_docked": stats(both,
                                                        "reduction_peak_fz_quasi_static_N"),
            "reduction_impact_both_docked": stats(both, "reduction_peak_fz_impact_N")}


def _plot_study(rows, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    grid = [r for r in rows if not any("." in k for k in r)]
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.2))
    lab = [f"{r['x_error_mm']},{r['y_error_mm']},{r['yaw_error_deg']}" for r in grid]
    xs = np.arange(len(grid))
    ax[0].bar(xs - 0.2, [r["impedance"]["peak_fz_N"] for r in grid], 0.4, label="impedance",
              color=["tab:blue" if r["impedance"]["docked"] else "lightsteelblue"
                     for r in grid])
    ax[0].bar(xs + 0.2, [r["compliant"]["peak_fz_N"] for r in grid], 0.4, label="compliant",
              color=["tab:orange" if r["compliant"]["docked"] else "navajowhite"
                     for r in grid])
    ax[0].set_title("pale: did not dock before the 12 s limit", fontsize=9)
    ax[0].set_xticks(xs, lab, rotation=90, fontsize=7)
    ax[0].set_ylabel("peak |F_z| [N]")
    ax[0].set_xlabel("pose error x [mm], y [mm], yaw [deg]")
    ax[0].legend()
    red = [100 * r["reduction_peak_fz_N"] if r["impedance"]["peak_fz_N"] > 1.0 else 0.0
           for r in grid]
    ax[1].bar(xs, red, color=["tab:green" if r["impedance"]["docked"] else "palegreen"
                              for r in grid])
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
    """Peak |F_z| of both controllers along the X error, and against the impedance's
    lateral stiffness at 10 mm X."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    line = sorted((r for r in rows if r["y_error_mm"] == 0 and r["yaw_error_deg"] == 0
                   and not any("." in k for k in r) and r["x_error_mm"] >= 0),
                  key=lambda r: r["x_error_mm"])
    klat = sorted((r for r in rows if "imp.K_lat" in r), key=lambda r: r["imp.K_lat"])
    nominal = [r for r in line if r["x_error_mm"] == 10]
    fig, ax = plt.subplots(1, 2, figsize=(11, 4))
    x = [r["x_error_mm"] for r in line]
    for c, mk in (("impedance", "o-"), ("compliant", "s-")):
        ax[0].plot(x, [r[c]["peak_fz_N"] for r in line], mk, label=c + " peak")
        ax[0].plot(x, [r[c]["peak_fz_quasi_static_N"] for r in line], mk[0] + "--",
                   label=c + " quasi-static")
    ax[0].set_xlabel("X pose error [mm]")
    ax[0].set_ylabel("|F_z| [N]")
    ax[0].legend(fontsize=8)
    if klat and nominal:
        k = [r["imp.K_lat"] for r in klat] + [2000.0]
        red = [100 * r["reduction_peak_fz_N"] for r in klat] + \
            [100 * nominal[0]["reduction_peak_fz_N"]]
        ax[1].semilogx(k, red, "o-", label="reduction of peak |F_z|")
        fx = [r["impedance"]["peak_fx_N"] for r in klat] + [nominal[0]["impedance"]["peak_fx_N"]]
        ax[1].axhline(20.0, color="k", ls="--", lw=1, label="paper: ~20 %")
        ax2 = ax[1].twinx()
        ax2.semilogx(k, fx, "^:", color="tab:red", label="impedance peak |F_x|")
        ax2.axhline(nominal[0]["compliant"]["peak_fx_N"], color="tab:red", lw=0.8,
                    label="compliant peak |F_x|")
        ax2.set_ylabel("|F_x| [N]", color="tab:red")
        ax2.legend(fontsize=8, loc="lower right")
        ax[1].set_xlabel("impedance lateral stiffness K_lat [N/m] (10 mm X error)")
        ax[1].set_ylabel("1 - peak_fz(compliant)/peak_fz(impedance) [%]")
        ax[1].legend(fontsize=8, loc="upper left")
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
    sig = ["ft.F_r_world.fx", "ft.F_r_world.fz", "mon.F_qs.fz", "contact.rel.pos.x",
           "contact.rel.pos.z", "mon.in_contact"]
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
        ax[1].plot(tt, s["mon.F_qs.fz"], color="k" if c == "impedance" else "tab:cyan",
                   ls="--", lw=0.8, label=c + " (50 ms mean: quasi-static)")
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
    ap.add_argument("what", choices=("bench", "convergence", "study", "fig12"))
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--repeat", type=int, default=3, help="bench: plain runs (median)")
    ap.add_argument("--no-plot", dest="plot", action="store_false")
    ap.add_argument("--out", default=None, help="write the numbers to this JSON file")
    a = ap.parse_args(argv)
    res = {"bench": bench, "convergence": convergence, "study": study, "fig12": fig12}[a.what](a)
    if a.out:
        Path(a.out).write_text(json.dumps(res, indent=1, default=float))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
