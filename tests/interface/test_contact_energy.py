"""The contact model's energy: the Hunt-Crossley law, not the integrator, sets what an
impact and a slide lose."""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from oisi_verif.interface.contact import ContactModel, ContactParams, MountParams
from oisi_verif.interface.contact_layout import O, Q, S

FREE = MountParams(0, 0, 0, 0, 0, 0, 0, 0)


def hunt_crossley_restitution(v0, K, n, c, m, contacts):
    """Restitution of ``contacts`` equal Hunt-Crossley points carrying a mass m in pure
    translation (the reference, integrated to 1e-11)."""

    def f(t, y):
        d, dd = y
        F = contacts * K * max(d, 0.0) ** n * (1.0 + c * dd) if d > 0 else 0.0
        return [dd, -max(F, 0.0) / m]

    def out(t, y):
        return y[0] + 1e-12 if t > 1e-6 else 1.0

    out.terminal, out.direction = True, -1
    sol = solve_ivp(f, [0.0, 0.01], [0.0, v0], rtol=1e-11, atol=1e-15, events=out, max_step=1e-6)
    return -sol.y[1, -1] / v0


def drop(v0=0.03, step=1e-3, **contact):
    """The active interface (1 kg, free) falls flat at v0 onto the passive's housing face,
    far beside the ring: its four guide-surface vertices hit together. Returns the
    rebound speed over the impact speed and the substeps taken."""
    m = ContactModel(contact=ContactParams(**contact), mount=FREE)
    R, x = m.seated_pose(0.3, 0.0, 0.0, 0.0)
    zv = (x + R @ m.ring.vertices()[0])[2]
    x = x + np.array([0.0, 0.0, m.ring.z_out + 0.2e-3 - zv])
    m.set_pose(R, x, v=(0.0, 0.0, -v0))
    m.set_mount(*m.sensor_pose_of(R, x))
    vz, subs = [], 0
    for _ in range(int(0.02 / step)):
        m.advance(step)
        subs += m.out[O.SUBSTEPS]
        vz.append(m.s[S.V + 2])
    return max(vz) / v0, subs


def test_hunt_crossley_reference_restitution_is_what_the_law_gives():
    # c_hc = 1.5 (1 - e) / v is the small-dissipation approximation: e ~ 0.8 at 30 mm/s
    e = hunt_crossley_restitution(0.03, 2.3e9, 1.5, 10.0, 1.0, 4)
    assert 0.8 < e < 0.86
    assert hunt_crossley_restitution(0.03, 2.3e9, 1.5, 0.0, 1.0, 4) == pytest.approx(1.0, abs=1e-6)


@pytest.mark.parametrize("step", [1e-3, 1e-2])
def test_a_four_vertex_drop_rebounds_as_hunt_crossley_says_at_the_production_step(step):
    """The issue's limit: within 0.1 of the Hunt-Crossley value at 30 mm/s; the model is
    within 0.05 at the production substep (0.5 ms, event control on), whatever the
    communication step."""
    cp = ContactParams()
    e_ref = hunt_crossley_restitution(0.03, cp.K, cp.n, cp.c_hc, 1.0, 4)
    e, _ = drop(step=step)
    assert abs(e - e_ref) < 0.05
    assert e < e_ref  # the integrator may only take energy away


def test_without_resolving_the_impact_the_integrator_sets_the_restitution():
    cp = ContactParams()
    e_ref = hunt_crossley_restitution(0.03, cp.K, cp.n, cp.c_hc, 1.0, 4)
    e_off, n_off = drop(resolve=0.0)
    e_on, n_on = drop()
    assert e_off < e_ref - 0.2  # what the fixed 0.5 ms substep did
    assert n_on < n_off + 400  # resolving costs a few hundred substeps


def test_restitution_converges_to_the_law_as_the_substep_shrinks():
    cp = ContactParams()
    e_ref = hunt_crossley_restitution(0.03, cp.K, cp.n, cp.c_hc, 1.0, 4)
    e_fine, _ = drop(step=2e-6, resolve=0.0, touch_force=0.0)
    assert e_fine == pytest.approx(e_ref, abs=0.015)


def test_a_frictionless_slide_loses_only_what_the_contacts_dissipate():
    """The active (free, under gravity) is set down on the passive ring 15 mm off its axis
    with mu = 0: it slides, tumbles and drops into the seat. Kinetic + potential + elastic
    energy + the work of the Hunt-Crossley damping stays at its start value: the integrator
    adds nothing and loses less than 5 % of the energy exchanged."""
    g = 9.81
    cp = ContactParams(mu=0.0)
    m = ContactModel(contact=cp, mount=FREE, gravity=(0.0, 0.0, -g))
    probe = ContactModel(contact=cp, mount=FREE)
    # the lowest height above the seat at which the offset active touches nothing
    for dz in np.arange(0.0, 0.03, 1e-5):
        R, x = m.seated_pose(0.015, 0.0, dz, 0.0)
        probe.set_pose(R, x)
        probe.set_mount(*probe.sensor_pose_of(R, x))
        probe.advance(1e-7)
        if probe.out[O.COUNT] == 0:
            break
    R, x = m.seated_pose(0.015, 0.0, dz + 1e-6, 0.0)
    m.set_pose(R, x)
    m.set_mount(*m.sensor_pose_of(R, x))
    inertia = m.body.inertia

    def energy():
        v, w, Rm = m.s[S.V : S.V + 3], m.s[S.W : S.W + 3], m.R
        kin = 0.5 * m.body.mass * v @ v + 0.5 * w @ (Rm @ np.diag(inertia) @ Rm.T) @ w
        return kin + m.body.mass * g * m.s[S.COM + 2] + m.out[O.ELASTIC]

    e0 = energy()
    balance = []
    for _ in range(300):
        m.advance(1e-3)
        balance.append(energy() + m.q[Q.DISSIPATED] - e0)
    released = m.body.mass * g * dz
    assert m.relative_pose()[0] == pytest.approx(np.zeros(3), abs=1e-5)  # it seated
    assert max(balance) < 1e-3 * released  # no energy from nowhere
    assert -min(balance) < 0.05 * released  # integrator loss
    assert m.q[Q.DISSIPATED] > 0.5 * released  # the impacts dissipated it
