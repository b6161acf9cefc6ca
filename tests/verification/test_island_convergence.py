"""OISI-015 on an extent whose worst case is a failure inside the boundary (the property
search's counterexample): the failing point is re-run at the base and the refined
discretisation, and a failure that the refined model does not repeat is not converged.
Before, such a worst case carried no first failure and the check reported the extent as
censored, with 0 % change."""

from types import SimpleNamespace

from oisi_verif.verification.quantifiers import Convergence


class _Campaign:
    """Runs answer from ``docks[(step_scale, refine)]``."""

    def __init__(self, docks):
        self.docks, self.tasks = docks, []

    def run_seed(self, req, point):
        return 7

    def task(self, path, point, seed, scale, refine):
        self.tasks.append((path, dict(point), seed, scale, refine))
        return (scale, refine)

    def evaluate(self, req, tasks):
        return [
            {"status": "ok", "metrics": {"docked": 1.0 if self.docks[t] else 0.0}} for t in tasks
        ]


def _island(docks):
    cp = _Campaign(docks)
    ext = {"success": "docked", "radius": "yaw_deg"}
    other = SimpleNamespace(uid="REQ-1")
    out = Convergence()._island_convergence(
        cp, other, "s.yml", ext, {"yaw_deg": 5.0}, 1.0, "geometry", "geometry"
    )
    return out, cp.tasks


def test_a_failure_that_persists_refined_is_converged():
    (change, n, diag), tasks = _island({(1.0, ""): False, (1.0, "geometry"): False})
    assert change == 0.0 and n == 2
    assert "fails refined too" in diag[0] and "yaw_deg=5" in diag[0]
    # the counterexample's own point and seed, at both discretisations
    assert [t[1:] for t in tasks] == [
        ({"yaw_deg": 5.0}, 7, 1.0, ""),
        ({"yaw_deg": 5.0}, 7, 1.0, "geometry"),
    ]


def test_a_failure_the_refined_model_docks_is_not_converged():
    (change, n, diag), _ = _island({(1.0, ""): False, (1.0, "geometry"): True})
    assert change == 100.0
    assert "docks refined: not converged" in diag[0]
