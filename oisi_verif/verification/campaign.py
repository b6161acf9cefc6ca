"""The campaign engine: every requirement checked, with a signed margin and a verdict.

For each requirement, by its quantifier:

- ``value`` (analysis, inspection, review): one run at the nominal point;
- ``forall``: a design-of-experiments batch (corners + Sobol points) in parallel, then a
  hypothesis search aimed at the smallest margin (``target(-margin)``), started from the
  batch's worst case, shrinking any counterexample to the simplest failing scenario;
- ``percentile``: the batch, and the q-th percentile of the metric;
- ``paired_ratio``: the batch run on two scenarios with the same points and seeds
  (common random numbers); per pair the reduction ``1 - metric / metric_baseline``;
  aggregated by ``min`` (every pair, searched by hypothesis too) or ``mean``. With the
  criterion's ``pair_success`` metric, a pair in which either run did not succeed
  (metric < 0.5) is a *failed pair*: the requirement FAILs with it as the
  counterexample, whatever the other pairs' ratios (a pair with an ERROR run stays an
  error);
- ``extent``: the largest radius of a success region, by bisection along rays (all rays
  of one bisection level run as one parallel batch); then a hypothesis search inside
  the required disk for a failing point that bisection along rays could miss;
- ``convergence``: the worst case of other requirements re-run with half the base
  step; the largest relative change of their metric, in %.

Verdicts: PASS (margin >= 0), FAIL (a run that completed violates the criterion),
ERROR (runs failed and no completed run violates it: nothing can be claimed),
INCONCLUSIVE (|margin| below the criterion's ``resolution``).

Every run is stored in ``runs.jsonl`` as it finishes; ``resume`` reuses the stored
runs by their key, so an interrupted campaign re-runs nothing that finished.
"""

from __future__ import annotations

import hashlib
import json
import logging
import time
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any, Callable, Mapping, Sequence

import numpy as np

from ..errors import ConfigError
from ..quantities import factor
from .space import doe, strategy
from .requirements import Requirement
from .runner import Task, prepared, replay_command, run_task

log = logging.getLogger(__name__)

PASS, FAIL, ERROR, INCONCLUSIVE = "PASS", "FAIL", "ERROR", "INCONCLUSIVE"


@dataclass(frozen=True)
class Profile:
    """Budget of a campaign: DOE size, hypothesis examples, rays of an extent search."""

    name: str
    n_sobol: int
    examples: int
    shrink_budget: int
    rays: int
    max_corners: int = 64


PROFILES = {
    "ci": Profile("ci", n_sobol=4, examples=4, shrink_budget=6, rays=8, max_corners=16),
    "default": Profile("default", n_sobol=16, examples=12, shrink_budget=20, rays=24),
    "deep": Profile("deep", n_sobol=64, examples=60, shrink_budget=80, rays=72, max_corners=256),
}


@dataclass(frozen=True)
class FailedPair:
    """A pair of a ``paired_ratio`` requirement in which a run did not meet the criterion's
    ``pair_success`` metric (>= 0.5): it fails the requirement, it is never left out."""

    did_not_succeed: tuple[str, ...]  # the scenario file(s) whose run did not succeed
    success: tuple[float, float]      # the success metric in (scenario, baseline scenario)
    run: str                          # key of the (first) run that did not succeed

    def describe(self, metric: str) -> dict:
        return {"success_metric": metric, "did_not_succeed": list(self.did_not_succeed),
                "success": {"scenario": self.success[0], "baseline_scenario": self.success[1]},
                "run": self.run}


def stable_seed(*parts: Any) -> int:
    """A 31-bit seed from any parts (independent of PYTHONHASHSEED)."""
    h = hashlib.sha256(json.dumps(parts, sort_keys=True, default=str).encode()).digest()
    return int.from_bytes(h[:4], "little") & 0x7FFFFFFF


def run_seed_for(campaign_seed: int, uid: str, scenario: str | Path,
                 point: Mapping[str, Any]) -> int:
    """The seed the campaign gives a run of requirement ``uid`` at ``point``."""
    if not prepared(str(scenario))[1].seed_to:
        return 0
    return stable_seed(campaign_seed, uid, {k: repr(v) for k, v in sorted(point.items())})


class _no_local_constants:
    """Reproducible hypothesis generation: without this, hypothesis mixes into its draws
    constants harvested from whatever "local" modules happen to be imported (those under
    the working directory), so the same seed would search different points depending on
    the folder it is run from and on what the process imported before. The harvest is
    switched off for the duration of a search (an internal of hypothesis; if it moves,
    the search still runs, merely less reproducibly, and a warning says so)."""

    def __enter__(self):
        self._saved = None
        try:
            from hypothesis.internal.conjecture import providers as p
            empty = p.Constants()
            self._p, self._saved = p, p._get_local_constants
            p._get_local_constants = lambda: empty
            p.CONSTANTS_CACHE.cache.clear()
        except (ImportError, AttributeError) as exc:  # pragma: no cover
            log.warning("cannot pin hypothesis' local constants (%s); searches may differ "
                        "between working directories", exc)
        return self

    def __exit__(self, *exc):
        if self._saved is not None:
            self._p._get_local_constants = self._saved
            self._p.CONSTANTS_CACHE.cache.clear()
        return False


class RunStore:
    """Append-only store of finished runs (``runs.jsonl``), keyed by ``Task.key()``."""

    def __init__(self, path: Path | None, resume: bool):
        self.path = path
        self.runs: dict[str, dict] = {}
        self.reused = 0
        if path is not None and resume and path.exists():
            good = []
            for line in path.read_text().splitlines():
                try:
                    r = json.loads(line)
                except json.JSONDecodeError:
                    continue  # a line cut by the interruption
                self.runs[r["key"]] = r
                good.append(line)
            # drop the cut line so that new runs are appended on lines of their own
            path.write_text("".join(g + "\n" for g in good))

    def get(self, key: str) -> dict | None:
        r = self.runs.get(key)
        if r is not None:
            self.reused += 1
        return r

    def put(self, uid: str, result: dict) -> None:
        self.runs[result["key"]] = result
        if self.path is not None:
            with open(self.path, "a") as f:
                f.write(json.dumps({**result, "requirement": uid}, default=str) + "\n")


class Campaign:
    """Runs requirements against scenarios with one executor, profile and seed."""

    def __init__(self, requirements: Sequence[Requirement], scenarios_dir: Path, *,
                 profile: Profile, seed: int, executor, store: RunStore,
                 overrides: Mapping[str, Any] | None = None,
                 progress: Callable[[str, int], None] | None = None, backend: str = "native",
                 run_timeout_s: float | None = None):
        self.requirements = list(requirements)
        self.by_uid = {r.uid: r for r in self.requirements}
        self.scenarios_dir = Path(scenarios_dir)
        self.profile = profile
        self.seed = int(seed)
        self.executor = executor
        self.store = store
        self.overrides = dict(overrides or {})
        self.backend = backend
        self.run_timeout_s = run_timeout_s
        self.progress = progress or (lambda what, n: None)
        self.results: dict[str, dict] = {}
        self.executed = 0

    # ------------------------------------------------------------- plumbing
    def scenario_path(self, name: str, req: Requirement, fld: str) -> str:
        p = Path(name)
        if not p.is_absolute():
            p = self.scenarios_dir / p
        if not p.exists():
            raise ConfigError(f"unknown scenario '{name}' (not in {self.scenarios_dir})",
                              source=req.path, field=fld)
        return str(p)

    def budget(self, req: Requirement) -> Profile:
        over = (req.campaign or {}).get(self.profile.name) or {}
        return replace(self.profile, **{k: v for k, v in over.items()
                                        if k in Profile.__dataclass_fields__ and k != "name"})

    def run_seed(self, req: Requirement, point: Mapping[str, Any]) -> int:
        """The seed of one run: a hash of (campaign seed, requirement, point); 0 when the
        requirement's scenario has no random inputs (no ``seed_to``)."""
        if req.scenario:
            return run_seed_for(self.seed, req.uid, self._primary(req), point)
        return stable_seed(self.seed, req.uid, {k: repr(v) for k, v in sorted(point.items())})

    def task(self, scenario: str, point: Mapping[str, Any], seed: int,
             step_scale: float = 1.0, refine: str = "") -> Task:
        return Task(scenario, dict(point), seed, step_scale, self.overrides,
                    backend=self.backend, timeout_s=self.run_timeout_s, refine=refine)

    def evaluate(self, req: Requirement, tasks: Sequence[Task]) -> list[dict]:
        """Run tasks (reusing stored runs), store each, return results in task order."""
        keys = [t.key() for t in tasks]
        out: list[dict | None] = [self.store.get(k) for k in keys]
        todo: dict[str, int] = {}  # each distinct run once, even if asked for twice
        for i, r in enumerate(out):
            if r is None and keys[i] not in todo:
                todo[keys[i]] = i
        if todo:
            results = self.executor.map(run_task, [tasks[i] for i in todo.values()],
                                        progress=lambda n: self.progress("run", n))
            for r in results:
                self.store.put(req.uid, r)
            self.executed += len(todo)
            out = [r if r is not None else self.store.runs[k] for r, k in zip(out, keys)]
        return out  # type: ignore[return-value]

    def metric_value(self, req: Requirement, run: dict, metric: str | None = None) -> float | None:
        """The run's metric converted to the requirement's unit (None for an ERROR run)."""
        if run["status"] != "ok":
            return None
        name = metric or req.criterion.metric
        if name not in run["metrics"]:
            raise ConfigError(f"metric '{name}' is not computed by the scenario",
                              source=req.path, field="criterion.metric")
        v = run["metrics"][name]
        unit = (run.get("metric_units") or {}).get(name, "")
        if not unit and req.criterion.unit in ("", "1"):
            return v
        try:
            return v * factor(unit, req.criterion.unit)
        except ValueError as exc:
            raise ConfigError(f"metric '{name}' is in {unit or 'no unit'}: {exc}",
                              source=req.path, field="criterion.unit") from None

    def _primary(self, req: Requirement) -> str:
        return self.scenario_path(req.scenario, req, "verification.scenario")

    # ------------------------------------------------------------ checking
    def check(self) -> None:
        """Validate scenarios, metrics and units of every requirement before running."""
        for req in self.requirements:
            c = req.criterion
            if c.quantifier == "convergence":
                continue
            paths = [("verification.scenario", req.scenario)]
            if c.quantifier == "paired_ratio":
                paths.append(("verification.baseline_scenario", req.baseline_scenario))
            for fld, name in paths:
                path = self.scenario_path(name, req, fld)
                scn, space, metrics = prepared(path)
                if c.quantifier == "extent":
                    ext = c.extent
                    for k in ("radius", "angle"):
                        n = ext.get(k)
                        if n is not None and n not in space.space:
                            raise ConfigError(f"'{n}' is not a dimension of the space of {name}",
                                              source=req.path, field=f"criterion.extent.{k}")
                    if ext["success"] not in metrics:
                        raise ConfigError(f"unknown metric '{ext['success']}' (scenario {name} "
                                          f"has: {', '.join(metrics) or 'none'})",
                                          source=req.path, field="criterion.extent.success")
                    r_unit = space.space[ext["radius"]].unit
                    try:
                        factor(r_unit, c.unit)
                    except ValueError as exc:
                        raise ConfigError(str(exc), source=req.path, field="criterion.unit") \
                            from None
                    continue
                if c.metric not in metrics:
                    raise ConfigError(f"unknown metric '{c.metric}' (scenario {name} has: "
                                      f"{', '.join(metrics) or 'none'})", source=req.path,
                                      field="criterion.metric")
                if c.pair_success and c.pair_success not in metrics:
                    raise ConfigError(f"unknown metric '{c.pair_success}' (scenario {name} "
                                      f"has: {', '.join(metrics) or 'none'})", source=req.path,
                                      field="criterion.pair_success")
                spec = metrics[c.metric]
                mu = "1" if c.quantifier == "paired_ratio" else spec.unit
                if mu is not None and (mu or c.unit not in ("", "1")):
                    try:
                        factor(mu, c.unit)
                    except ValueError as exc:
                        raise ConfigError(f"metric '{c.metric}' is in {mu or 'no unit'}, the "
                                          f"threshold in {c.unit}: {exc}", source=req.path,
                                          field="criterion.unit") from None

    # ---------------------------------------------------------------- verify
    def run(self) -> list[dict]:
        order = [r for r in self.requirements if r.criterion.quantifier != "convergence"]
        order += [r for r in self.requirements if r.criterion.quantifier == "convergence"]
        for req in order:
            t0 = time.perf_counter()
            try:
                res = self.verify(req)
            except ConfigError:
                raise
            except Exception as exc:  # the campaign goes on
                log.exception("requirement %s could not be verified", req.uid)
                res = self._result(req, ERROR, None, None, 0, diagnostics=[
                    f"{type(exc).__name__}: {exc}"])
            res["wall_time_s"] = time.perf_counter() - t0
            self.results[req.uid] = res
            self.progress("requirement", 1)
        return [self.results[r.uid] for r in self.requirements]

    def verify(self, req: Requirement) -> dict:
        q = req.criterion.quantifier
        if q == "value":
            return self._verify_value(req)
        if q in ("forall", "percentile"):
            return self._verify_batch(req)
        if q == "paired_ratio":
            return self._verify_paired(req)
        if q == "extent":
            return self._verify_extent(req)
        return self._verify_convergence(req)

    def _result(self, req, verdict, value, margin, runs, *, worst=None, counter=None,
                errors=0, diagnostics=None, details=None, scenario=None) -> dict:
        c = req.criterion
        return {
            "uid": req.uid, "title": req.title, "text": req.text, "method": req.method,
            "quantifier": c.quantifier, "criterion": c.describe(), "metric": c.metric,
            "comparator": c.comparator, "threshold": c.threshold, "unit": c.unit,
            "verdict": verdict, "value": value, "margin": margin, "runs": runs, "errors": errors,
            "scenario": scenario if scenario is not None else req.scenario,
            "baseline_scenario": req.baseline_scenario,
            "worst_case": worst, "counterexample": counter,
            "diagnostics": diagnostics or [], "details": details or {},
            "links": list(req.links), "rationale": req.rationale,
        }

    def _verdict(self, req, margin, errors, failed_ok) -> str:
        if failed_ok:
            return FAIL
        if errors:
            return ERROR
        if margin is None:
            return ERROR
        res = req.criterion.resolution
        if res and abs(margin) < res:
            return INCONCLUSIVE
        return PASS if req.criterion.satisfied(margin) else FAIL

    def _case(self, req, scenario, point, seed, value, margin, key=None) -> dict:
        path = Path(scenario)
        if not path.is_absolute():
            path = self.scenarios_dir / path
        try:
            shown = str(path.resolve().relative_to(Path.cwd()))
        except ValueError:
            shown = str(path)
        return {"parameters": dict(point), "value": value, "margin": margin, "seed": seed,
                "run": key,
                "replay": replay_command(shown, point, seed, self.overrides)}

    def _errors(self, runs) -> list[str]:
        return [f"run {r['key']} {r['point']}: {r['error']}" for r in runs if r["status"] != "ok"]

    # value --------------------------------------------------------------
    def _verify_value(self, req):
        path = self._primary(req)
        _, space, _ = prepared(path)
        point: dict = {}
        seed = self.run_seed(req, point)
        run = self.evaluate(req, [self.task(path, point, seed)])[0]
        v = self.metric_value(req, run)
        if v is None:
            return self._result(req, ERROR, None, None, 1, errors=1,
                                diagnostics=self._errors([run]))
        m = req.criterion.margin(v)
        worst = self._case(req, req.scenario, point, seed, v, m, run["key"])
        bad = not req.criterion.satisfied(m)
        return self._result(req, self._verdict(req, m, 0, bad), v, m, 1, worst=worst,
                            counter=worst if bad else None)

    # forall / percentile ----------------------------------------------------
    def _points(self, req, space):
        b = self.budget(req)
        return doe(space, b.n_sobol, stable_seed(self.seed, req.uid, "doe"), b.max_corners)

    def _verify_batch(self, req):
        path = self._primary(req)
        _, space, _ = prepared(path)
        points = self._points(req, space)
        seeds = [self.run_seed(req, p) for p in points]
        runs = self.evaluate(req, [self.task(path, p, s) for p, s in zip(points, seeds)])
        vals = [self.metric_value(req, r) for r in runs]
        ok = [(p, s, v, r) for p, s, v, r in zip(points, seeds, vals, runs) if v is not None]
        errors = len(runs) - len(ok)
        c = req.criterion
        if not ok:
            return self._result(req, ERROR, None, None, len(runs), errors=errors,
                                diagnostics=self._errors(runs))
        margins = [c.margin(v) for _, _, v, _ in ok]
        k = int(np.argmin(margins))
        p, s, v, r = ok[k]
        worst = self._case(req, req.scenario, p, s, v, margins[k], r["key"])
        details = {"margins": margins, "points": [o[0] for o in ok]}
        if c.quantifier == "percentile":
            values = np.array([o[2] for o in ok])
            # the tail that matters: the high tail for an upper bound, the low one otherwise
            q = c.percentile if c.comparator in ("<=", "<") else 100 - c.percentile
            value = float(np.percentile(values, q))
            margin = c.margin(value)
            verdict = self._verdict(req, margin, errors, not c.satisfied(margin))
            return self._result(req, verdict, value, margin, len(runs), worst=worst,
                                errors=errors, diagnostics=self._errors(runs), details=details)
        n_runs = len(runs)
        counter = None
        if space.names():
            found, extra = self._search(req, space, lambda pt: self._forall_margin(req, path, pt),
                                        start=p)
            n_runs += extra["evaluations"]
            if extra["worst"] is not None and extra["worst"]["margin"] < margins[k]:
                wp = extra["worst"]
                worst = self._case(req, req.scenario, wp["point"], self.run_seed(req, wp["point"]),
                                   wp["value"], wp["margin"])
            if found is not None:
                counter = self._case(req, req.scenario, found["point"],
                                     self.run_seed(req, found["point"]), found["value"],
                                     found["margin"])
            errors += extra["errors"]
        margin = worst["margin"]
        failed = not c.satisfied(margin)
        verdict = self._verdict(req, margin, errors, failed)
        if failed and counter is None:
            counter = worst
        return self._result(req, verdict, worst["value"], margin, n_runs, worst=worst,
                            counter=counter, errors=errors, diagnostics=self._errors(runs),
                            details=details)

    def _forall_margin(self, req, path, point):
        seed = self.run_seed(req, point)
        run = self.evaluate(req, [self.task(path, point, seed)])[0]
        v = self.metric_value(req, run)
        return None if v is None else (v, req.criterion.margin(v))

    # hypothesis search -------------------------------------------------------
    def _search(self, req, space, margin_of, *, start=None, restrict=None):
        """Hypothesis search for the smallest margin; returns (shrunk counterexample or
        None, {"evaluations", "errors", "worst", "fails"}). ``margin_of(point)`` gives
        (value, margin), None for an error run, a string to skip the point, or a
        :class:`FailedPair` (a failure without a margin)."""
        from hypothesis import HealthCheck, Phase, Verbosity, given, seed, settings
        from hypothesis import target as hyp_target
        b = self.budget(req)
        cache: dict[str, Any] = {}
        stats = {"evaluations": 0, "errors": 0, "worst": None, "fails": []}
        limit = b.examples + b.shrink_budget

        def key(pt):
            return json.dumps({k: repr(v) for k, v in sorted(pt.items())})

        def prop(point):
            kk = key(point)
            if kk not in cache:
                if stats["evaluations"] >= limit:
                    cache[kk] = "skip"  # past the budget: new points are not run
                else:
                    stats["evaluations"] += 1
                    cache[kk] = margin_of(point)
            r = cache[kk]
            if isinstance(r, str):  # past the budget, or a point where the metric is undefined
                return
            if r is None:
                stats["errors"] += 1
                return
            if isinstance(r, FailedPair):  # a failure without a margin
                stats["fails"].append({"point": dict(point), "value": None, "margin": None,
                                       "failed_pair": r})
                raise AssertionError("failed pair")
            value, margin = r
            if stats["worst"] is None or margin < stats["worst"]["margin"]:
                stats["worst"] = {"point": dict(point), "value": value, "margin": margin}
            hyp_target(-max(min(float(margin), 1e300), -1e300), label="negative margin")
            if not req.criterion.satisfied(margin):
                stats["fails"].append({"point": dict(point), "value": value, "margin": margin})
                raise AssertionError(f"margin {margin}")

        # The batch's worst case is not given as an explicit example: hypothesis does not
        # shrink explicit examples, and a shrunk counterexample is what this search is for.
        test = given(strategy(space, restrict=restrict))(prop)
        test = settings(max_examples=max(1, b.examples), deadline=None, database=None,
                        derandomize=False, verbosity=Verbosity.quiet,
                        suppress_health_check=list(HealthCheck),
                        phases=[Phase.explicit, Phase.generate, Phase.target, Phase.shrink],
                        report_multiple_bugs=False)(test)
        test = seed(stable_seed(self.seed, req.uid, "hypothesis"))(test)
        found = None
        try:
            with _no_local_constants():
                test()
        except AssertionError:
            found = stats["fails"][-1] if stats["fails"] else None
        except Exception as exc:  # hypothesis' own complaints must not stop the campaign
            log.warning("%s: hypothesis search stopped: %s: %s", req.uid, type(exc).__name__, exc)
            if stats["fails"]:  # a failed pair (no margin) counts as the worst
                found = min(stats["fails"], key=lambda f: -np.inf if f["margin"] is None
                            else f["margin"])
        return found, stats

    # paired ratio ------------------------------------------------------------
    def _verify_paired(self, req):
        path = self._primary(req)
        base = self.scenario_path(req.baseline_scenario, req, "verification.baseline_scenario")
        _, space, _ = prepared(path)
        points = self._points(req, space)
        c = req.criterion
        k_unit = factor("1", c.unit) if c.unit not in ("", "1") else 1.0
        names = (req.scenario, req.baseline_scenario)

        def pair(pts):
            seeds = [self.run_seed(req, p) for p in pts]
            tasks = [self.task(path, p, s) for p, s in zip(pts, seeds)]
            tasks += [self.task(base, p, s) for p, s in zip(pts, seeds)]
            runs = self.evaluate(req, tasks)
            n = len(pts)
            out = []
            for i in range(n):
                a, b = runs[i], runs[n + i]
                if a["status"] != "ok" or b["status"] != "ok":
                    out.append((None, a, b))
                    continue
                if c.pair_success:
                    got = tuple(float(r["metrics"][c.pair_success]) for r in (a, b))
                    bad = tuple(k for k, v in enumerate(got) if not v >= 0.5)
                    if bad:  # counted, never left out: the comparison needs both to succeed
                        out.append((FailedPair(tuple(names[k] for k in bad), got,
                                               (a["key"], b["key"])[bad[0]]), a, b))
                        continue
                va, vb = a["metrics"][c.metric], b["metrics"][c.metric]
                if not vb:  # no reference effect: the ratio says nothing here
                    out.append(("undefined", a, b))
                    continue
                out.append((((1.0 - va / vb) * k_unit, va, vb), a, b))
            return out, runs

        def failed_case(pt, fp):
            case = self._case(req, fp.did_not_succeed[0], pt, self.run_seed(req, pt), None,
                              None, fp.run)
            case["failed_pair"] = fp.describe(c.pair_success)
            return case

        pairs, runs = pair(points)
        ok = [(p, r) for p, (r, _, _) in zip(points, pairs) if isinstance(r, tuple)]
        failed = [(p, r) for p, (r, _, _) in zip(points, pairs) if isinstance(r, FailedPair)]
        errors = sum(1 for r, _, _ in pairs if r is None)
        diag = self._errors(runs)
        undefined = [p for p, (r, _, _) in zip(points, pairs) if r == "undefined"]
        if undefined:
            diag.append(f"{len(undefined)} pair(s) with a zero reference metric left out "
                        f"(ratio undefined), e.g. {undefined[0]}")
        if not ok and not failed:
            return self._result(req, ERROR, None, None, len(runs), errors=errors, diagnostics=diag)
        worst = None
        values = [r[0] for _, r in ok]
        margins = [c.margin(v) for v in values]
        if ok:
            k = int(np.argmin(margins))
            worst = self._case(req, req.scenario, ok[k][0], self.run_seed(req, ok[k][0]),
                               values[k], margins[k])
            worst["pair"] = {"metric": ok[k][1][1], "baseline_metric": ok[k][1][2]}
        details = {"pairs": [{"point": p, "value": r[0], "metric": r[1], "baseline": r[2]}
                             for p, r in ok]}
        n_runs = len(runs)
        counter = None
        if c.aggregate == "min" and space.names():
            def margin_of(pt):
                out, _ = pair([pt])
                r = out[0][0]
                if r == "undefined":
                    return "skip"
                return r if r is None or isinstance(r, FailedPair) else (r[0], c.margin(r[0]))
            start = ok[k][0] if ok else failed[0][0]
            found, extra = self._search(req, space, margin_of, start=start)
            n_runs += 2 * extra["evaluations"]
            errors += extra["errors"]
            for f in extra["fails"]:  # each point once (hypothesis may revisit one)
                if f.get("failed_pair") is not None and f["point"] not in [p for p, _ in failed]:
                    failed.append((f["point"], f["failed_pair"]))
            if extra["worst"] is not None and (worst is None or
                                               extra["worst"]["margin"] < worst["margin"]):
                wp = extra["worst"]
                worst = self._case(req, req.scenario, wp["point"],
                                   self.run_seed(req, wp["point"]), wp["value"], wp["margin"])
            if found is not None:
                counter = (failed_case(found["point"], found["failed_pair"])
                           if found.get("failed_pair") is not None else
                           self._case(req, req.scenario, found["point"],
                                      self.run_seed(req, found["point"]), found["value"],
                                      found["margin"]))
        if worst is None:
            value = margin = None
        elif c.aggregate == "min":
            value, margin = worst["value"], worst["margin"]
        elif c.aggregate == "mean":
            value = float(np.mean(values))
            margin = c.margin(value)
        else:
            value = float(np.max(values))
            margin = c.margin(value)
        if failed:
            # a pair where a run did not succeed fails the requirement whatever the ratios
            # of the others: no number is claimed for it (the successful pairs' aggregate
            # is in the diagnostics, first since it is the reason, and the worst case)
            details["failed_pairs"] = [{"point": p, **fp.describe(c.pair_success)}
                                       for p, fp in failed]
            diag.insert(0, f"{len(failed)} failed pair(s) ({c.pair_success} < 0.5 in "
                        f"{' / '.join(failed[0][1].did_not_succeed)} at {failed[0][0]})"
                        + (f"; over the {len(ok)} pair(s) where both runs succeeded the "
                           f"{c.aggregate} is {value:.6g} {c.unit} (margin {margin:.6g})"
                           if value is not None else "; no pair where both runs succeeded"))
            if counter is None or counter.get("failed_pair") is None:
                counter = failed_case(*failed[0])
            return self._result(req, FAIL, None, None, n_runs, worst=worst, counter=counter,
                                errors=errors, diagnostics=diag, details=details)
        failed_margin = not c.satisfied(margin)
        verdict = self._verdict(req, margin, errors, failed_margin)
        if failed_margin and counter is None:
            counter = worst
        return self._result(req, verdict, value, margin, n_runs, worst=worst, counter=counter,
                            errors=errors, diagnostics=diag, details=details)

    # extent ------------------------------------------------------------------
    def _verify_extent(self, req):
        path = self._primary(req)
        _, space, _ = prepared(path)
        c = req.criterion
        ext = c.extent
        b = self.budget(req)
        rdim = space.space[ext["radius"]]
        r_lo, r_hi = rdim.bounds()
        adim = space.space.get(ext.get("angle")) if ext.get("angle") else None
        n_rays = int(ext.get("rays", b.rays)) if self.profile.name == "deep" else b.rays
        resolution = float(ext.get("resolution", (r_hi - max(r_lo, 0.0)) / 64))
        to_req = factor(rdim.unit, c.unit)
        success = ext["success"]
        if adim is not None:
            a_lo, a_hi = adim.bounds()
            full = abs((a_hi - a_lo) * factor(adim.unit, "deg") - 360.0) < 1e-9
            n = n_rays
            angles = [a_lo + (a_hi - a_lo) * k / (n if full else max(n - 1, 1)) for k in range(n)]
            rays = [(a, 1.0) for a in angles]
        else:
            rays = [(None, 1.0)] + ([(None, -1.0)] if r_lo < 0 else [])
            r_lo = 0.0
        r_max = r_hi

        def point(ray, r):
            a, sign = ray
            pt = {ext["radius"]: sign * r}
            if adim is not None:
                pt[adim.name] = a
            return pt

        runs_all: list[dict] = []

        def ok_at(pts):
            seeds = [self.run_seed(req, p) for p in pts]
            runs = self.evaluate(req, [self.task(path, p, s) for p, s in zip(pts, seeds)])
            runs_all.extend(runs)
            return [(r["status"] == "ok" and r["metrics"].get(success, 0.0) >= 0.5, r)
                    for r in runs]

        # bisection, one parallel batch per level
        lo = [0.0] * len(rays)
        hi = [r_max] * len(rays)
        at_max = ok_at([point(ray, r_max) for ray in rays])
        open_rays = []
        for i, (good, _) in enumerate(at_max):
            if good:
                lo[i] = r_max
            else:
                open_rays.append(i)
        centre_ok = ok_at([point(rays[0], 0.0)])[0][0]
        if not centre_ok:
            open_rays = []
            lo = [0.0] * len(rays)
        while open_rays and max(hi[i] - lo[i] for i in open_rays) > resolution:
            mids = [0.5 * (lo[i] + hi[i]) for i in open_rays]
            res = ok_at([point(rays[i], m) for i, m in zip(open_rays, mids)])
            for i, m, (good, _) in zip(open_rays, mids, res):
                if good:
                    lo[i] = m
                else:
                    hi[i] = m
            open_rays = [i for i in open_rays if hi[i] - lo[i] > resolution]
        boundary = [lo[i] for i in range(len(rays))]
        k = int(np.argmin(boundary))
        value = boundary[k] * to_req
        censored = all(lo[i] >= r_max for i in range(len(rays)))
        wpt = point(rays[k], boundary[k])
        margin = c.margin(value)
        worst = self._case(req, req.scenario, wpt, self.run_seed(req, wpt), value, margin)
        fail_pt = point(rays[k], min(hi[k], r_max))
        worst["first_failure"] = None if censored else fail_pt
        details = {"boundary": [[(a if a is not None else 0.0), s * bnd * to_req]
                                for (a, s), bnd in zip(rays, boundary)],
                   "angle_unit": adim.unit if adim else None,
                   "radius_unit": c.unit, "resolution": resolution * to_req, "rays": len(rays)}
        counter = None
        # property search inside the required disk: every point there must succeed
        need_r = c.threshold / to_req
        restrict = {rdim.name: (max(min(r_lo, 0.0), -need_r) if adim is None else 0.0,
                                min(need_r, r_max))}
        if restrict[rdim.name][1] > 0:
            def margin_of(pt):
                got = ok_at([pt])[0]
                if got[1]["status"] != "ok":
                    return None
                r_here = abs(pt[rdim.name]) * to_req
                return (r_here, 1.0 if got[0] else -(c.threshold - r_here) - 1e-9)
            found, _ = self._search(req, space, margin_of, start=None, restrict=restrict)
            if found is not None:
                r_fail = abs(found["point"][rdim.name]) * to_req
                counter = self._case(req, req.scenario, found["point"],
                                     self.run_seed(req, found["point"]), r_fail,
                                     c.margin(r_fail))
                if r_fail < value:
                    value, margin = r_fail, c.margin(r_fail)
                    worst = counter
        # counted over the bisection and the search alike
        errors = sum(1 for r in runs_all if r["status"] != "ok")
        diag = self._errors(runs_all)
        if censored:
            diag.append(f"every ray succeeded up to the end of the searched range "
                        f"({r_max:g} {rdim.unit}): the extent is at least this")
        failed = not c.satisfied(margin)
        verdict = self._verdict(req, margin, errors, failed and errors == 0)
        if failed and counter is None:
            counter = self._case(req, req.scenario, fail_pt, self.run_seed(req, fail_pt),
                                 abs(fail_pt[rdim.name]) * to_req, margin)
        return self._result(req, verdict, value, margin, len(runs_all), worst=worst,
                            counter=counter, errors=errors, diagnostics=diag, details=details)

    # convergence ---------------------------------------------------------------
    def _verify_convergence(self, req):
        """Each other requirement's metric at its worst case, at the scenario's
        discretisation and refined along every axis of the criterion (``axes``: ``step``
        halves the base step and applies the scenario's ``discretisation.step`` factors,
        e.g. the contact substep; any other name applies ``discretisation.<name>``, e.g.
        the crest sample spacing). The value is the largest relative change."""
        changes = []
        diag = []
        runs = 0
        axes = req.criterion.axes
        variants = [(0.5, "step") if a == "step" else (1.0, a) for a in axes]
        for uid in req.of:
            other = self.by_uid.get(uid)
            res = self.results.get(uid)
            if other is None or res is None:
                diag.append(f"{uid}: not verified in this campaign (select it with --req)")
                continue
            wc = res.get("worst_case") or {"parameters": {}}
            pt = dict(wc.get("parameters") or {})
            oc = other.criterion
            if oc.quantifier == "extent":
                path = self.scenario_path(other.scenario, other, "verification.scenario")
                for axis, (scale, refine) in zip(axes, variants):
                    if not self._refinable([path], other, axis, diag):
                        continue
                    ch, n, d = self._extent_convergence(other, res, scale, refine, axis)
                    runs += n
                    diag += d
                    if ch is not None:
                        changes.append((f"{uid}@{axis}", ch))
                continue
            if oc.quantifier == "convergence":
                continue
            path = self.scenario_path(other.scenario, other, "verification.scenario")
            seed = self.run_seed(other, pt)
            paths = [path]
            if oc.quantifier == "paired_ratio":
                paths.append(self.scenario_path(other.baseline_scenario, other,
                                                "verification.baseline_scenario"))
            for axis, (scale, refine) in zip(axes, variants):
                if not self._refinable(paths, other, axis, diag):
                    continue
                tasks = [self.task(p, pt, seed, k, r) for p in paths
                         for k, r in ((1.0, ""), (scale, refine))]
                got = self.evaluate(req, tasks)
                runs += len(got)
                if any(g["status"] != "ok" for g in got):
                    diag += self._errors(got)
                    continue
                m = [g["metrics"][oc.metric] for g in got]
                if oc.quantifier == "paired_ratio" and oc.pair_success:
                    for t, g in zip(tasks, got):
                        if not g["metrics"][oc.pair_success] >= 0.5:
                            diag.append(f"{uid}@{axis}: the run of {Path(t.scenario).name} "
                                        f"{'refined' if t.refine else 'at the scenario'} did "
                                        f"not succeed ({oc.pair_success} < 0.5): its metric is "
                                        f"compared anyway")
                if oc.quantifier == "paired_ratio":
                    # the verified metric in each scenario; the reduction is reported beside
                    # it (a relative change of a reduction near zero would say nothing)
                    for name, full, fine in ((other.scenario, m[0], m[1]),
                                             (other.baseline_scenario, m[2], m[3])):
                        diag.append(f"{uid}@{axis}: {oc.metric} of {name}: {full:.6g}, "
                                    f"{fine:.6g} refined")
                        changes.append((f"{uid}:{name}@{axis}", abs(full - fine)
                                        / max(abs(full), abs(fine), 1e-12) * 100.0))
                    if m[2] and m[3]:
                        diag.append(f"{uid}@{axis}: reduction {100 * (1 - m[0] / m[2]):.4g} %, "
                                    f"{100 * (1 - m[1] / m[3]):.4g} % refined")
                    continue
                a, b = m[0], m[1]
                changes.append((f"{uid}@{axis}", abs(a - b) / max(abs(a), abs(b), 1e-12) * 100.0))
        if not changes:
            return self._result(req, ERROR, None, None, runs, diagnostics=diag or [
                "nothing to compare"], scenario="")
        name, worst_change = max(changes, key=lambda x: x[1])
        value = worst_change * factor("%", req.criterion.unit) if req.criterion.unit != "%" \
            else worst_change
        margin = req.criterion.margin(value)
        failed = not req.criterion.satisfied(margin)
        verdict = self._verdict(req, margin, 0, failed)
        worst = {"parameters": {"requirement": name}, "value": value, "margin": margin,
                 "replay": f"oisi-verif verify --req {name.split(':')[0].split('@')[0]} "
                           f"--req {req.uid}"}
        return self._result(req, verdict, value, margin, runs, worst=worst,
                            counter=worst if failed else None, diagnostics=diag,
                            details={"changes_percent": dict(changes)}, scenario="")

    def _refinable(self, paths, other, axis, diag) -> bool:
        """Whether every scenario of the requirement (``paths``: the scenario, and the
        baseline scenario of a paired ratio) declares the discretisation ``axis`` (the
        step always exists); an axis one lacks is skipped with a diagnostic."""
        if axis == "step":
            return True
        for path in paths:
            if axis not in (prepared(path)[0].raw.get("discretisation") or {}):
                diag.append(f"{other.uid}@{axis}: {Path(path).name} declares no "
                            f"discretisation '{axis}': not refined")
                return False
        return True

    def _extent_convergence(self, other, res, scale=0.5, refine="step", axis="step"):
        """Relative change [%] of the boundary radius along the worst ray, refined
        (``scale`` times the base step, the ``refine`` discretisation)."""
        path = self.scenario_path(other.scenario, other, "verification.scenario")
        _, space, _ = prepared(path)
        ext = other.criterion.extent
        wc = res.get("worst_case") or {}
        pt = dict(wc.get("parameters") or {})
        first_fail = wc.get("first_failure")
        rname = ext["radius"]
        if rname not in pt:
            return None, 0, [f"{other.uid}: no worst case to refine"]
        r_ok = abs(pt[rname])
        if first_fail is None:
            return 0.0, 0, [f"{other.uid}: extent censored at the search range; convergence "
                            "checked on nothing"]
        r_bad = abs(first_fail[rname])
        sign = 1.0 if pt[rname] >= 0 else -1.0
        rdim = space.space[rname]
        r_max = rdim.bounds()[1]
        # the campaign's resolution is too coarse to resolve a 1 % change at a small
        # boundary: refine both steps along the worst ray to 0.1 % of the radius
        tol = max(1e-3 * r_ok, 1e-6)
        n = 0
        found = []
        for scale, ref in ((1.0, ""), (scale, refine)):
            lo, hi = max(0.0, r_ok - 2 * (r_bad - r_ok)), min(r_max, r_bad + 2 * (r_bad - r_ok))
            for edge, want in ((lo, True), (hi, False)):
                p = {**pt, rname: sign * edge}
                run = self.evaluate(other, [self.task(path, p, self.run_seed(other, p),
                                                      scale, ref)])[0]
                n += 1
                good = run["status"] == "ok" and run["metrics"].get(ext["success"], 0) >= 0.5
                if good != want:  # the boundary moved out of the bracket: widen it
                    lo, hi = (0.0, r_max)
                    break
            while hi - lo > tol:
                mid = 0.5 * (lo + hi)
                p = {**pt, rname: sign * mid}
                run = self.evaluate(other, [self.task(path, p, self.run_seed(other, p),
                                                      scale, ref)])[0]
                n += 1
                if run["status"] == "ok" and run["metrics"].get(ext["success"], 0) >= 0.5:
                    lo = mid
                else:
                    hi = mid
            found.append(0.5 * (lo + hi))
        base, fine = found
        return abs(fine - base) / max(base, 1e-12) * 100.0, n, [
            f"{other.uid}@{axis}: boundary along the worst ray {base:.6g} {rdim.unit}, "
            f"{fine:.6g} {rdim.unit} refined"]
