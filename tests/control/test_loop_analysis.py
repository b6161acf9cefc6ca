"""The sampled linear model of the compliant loop: limits that can be checked by hand,
and agreement with the closed-loop co-simulation."""

import math
import warnings

import numpy as np
import pytest

from oisi_verif.control.loop_analysis import (
    LoopModel,
    _k_max,
    loop_transfer,
    margins,
    model_from_arm,
    stiffness_limit,
    sweep,
)
from oisi_verif.cosim.simulate import simulate

from .harness import scenario

# a loop without dynamics: a servo far faster than the sampling, no filter, rigid structure
IDEAL = dict(omega_s=2e5, zeta_s=1.0, k_str=1e15, filter_order=0, m=5.0)


def test_ideal_loop_is_stable_up_to_K_k_equal_1():
    # the set-point commanded from P[k] acts over [t_k+1, t_k+2] and the ideal servo has
    # reached it at t_k+2: x_d[k+1] = x_d[k] + K (F_d - k x_d[k-1]), z^2 - z + K k = 0,
    # |z| = 1 at K k = 1 (the REFERENCES.md rule "K k < 2" assumes no such cycle)
    lm = LoopModel(K=1e-5, delay=0, **IDEAL)
    assert stiffness_limit(lm) == pytest.approx(1.0 / 1e-5, rel=0.01)


def test_one_more_cycle_of_delay_lowers_the_limit_to_2_sin_pi_over_10():
    # z^3 - z^2 + K k = 0: stable up to K k = 2 sin(pi / 10) = 0.618
    lm = LoopModel(K=1e-5, delay=1, **IDEAL)
    assert stiffness_limit(lm) == pytest.approx(2 * math.sin(math.pi / 10) / 1e-5, rel=0.01)


def test_static_loop_gain_is_K_times_servo_contact_and_structure_in_series():
    lm = LoopModel(K=1e-6, m=5.0, omega_s=100.0, k_str=1e6)
    r = margins(lm, 1e6)
    k_ss = 1.0 / (1 / 5e4 + 1 / 1e6 + 1 / 1e6)
    assert r.loop_gain_per_cycle == pytest.approx(1e-6 * k_ss, rel=1e-12)
    # and it is the DC gain of the plant part of L(z) (L (z - 1) / K at z = 1)
    L = loop_transfer(lm, 1e6)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        z = 1.0 + 1e-9
        assert abs(complex(L(z)) * (z - 1.0) / 1e-6) == pytest.approx(k_ss, rel=1e-5)


def test_sweep_of_the_default_gains_is_stable_with_margins():
    lm = model_from_arm(1e-6, axis=2)
    res = sweep(lm, np.logspace(3, 9, 7))
    assert all(r.stable for r in res)
    assert min(r.gain_margin_db for r in res) > 3.0
    assert min(r.phase_margin_deg for r in res) > 40.0


def test_predicted_gain_limit_matches_the_co_simulation():
    # the test wall: 2e5 N/m with 100 N s/m, no structure compliance
    lm = model_from_arm(1e-6, axis=2, k_str=1e15, c_e=100.0)
    k_max = _k_max(lm, 2e5)
    assert 1.5e-6 < k_max < 4e-6

    def ripple(K):
        wall = {"z_wall": 0.3995, "k": 2e5, "c": 100.0}
        res = simulate(
            scenario(
                "compliant",
                stop_time=0.8,
                wall_params=wall,
                ctrl_params={
                    "target.pos.z": 0.39,
                    "d_standoff": 0.01,
                    "T1": 0.05,
                    "K_f": K,
                    "F_d": 10.0,
                },
                ft_params={"noise_force": 0.0, "noise_torque": 0.0},
                record=["wall.wrench.fz"],
            )
        )
        f = res.signals["wall.wrench.fz"]
        return np.ptp(f[500:600]), np.ptp(f[700:800])

    early, late = ripple(0.85 * k_max)
    assert late < 0.5 * early and late < 0.1  # decays: stable
    early, late = ripple(1.5 * k_max)
    assert late > 5.0  # bounces on the wall: unstable


def test_loop_margins_unit_gives_the_analysis_as_outputs_for_a_requirement():
    from oisi_verif.control.loop_unit import LoopMarginsUnit

    u = LoopMarginsUnit("loop")
    u.setup({"K": 1e-6, "axis": 2, "n_points": 7})
    u.initialize(0.0)
    lm = model_from_arm(1e-6, axis=2)
    assert u.m_eff == pytest.approx(lm.m)
    assert u.stable
    assert u.gain_margin_min_db == pytest.approx(
        min(r.gain_margin_db for r in sweep(lm, np.logspace(3, 9, 7)))
    )
    assert u.gain_factor == pytest.approx(u.K_max_rigid / 1e-6)
    assert 2.0 < u.gain_factor < 10.0
