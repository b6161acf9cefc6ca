"""Sampled linear model of the compliant docking loop (eqs 6-7) and its stability margins.

One axis of the loop, sampled at T (1 kHz), python-control objects::

    F_d --(+)--> K / (z - 1) --> z^-n_d --> G_arm+contact(z) --> P --> LPF(z) --+
           ^(-)                                                                 |
           +--------------------------------------------------------------------+

- ``K / (z - 1)``: eqs 6-7 along one axis, x_d[k+1] = x_d[k] + K (F_d - P[k]) (K = K_f
  along the approach axis with F_d the pressing force; K = K_c laterally with F_d = 0);
- ``z^-n_d``: extra cycles of latency (default 0). The integrator already holds one: a
  force sampled at t_k changes the set-point acting over [t_(k+1), t_(k+2)], which is
  exactly the timing of the co-simulation (contact at t_k -> sensor -> controller in
  the same Gauss-Seidel step -> arm over the next interval);
- ``G``: the inner position loop with the contact, ZOH-discretised. The position-
  controlled arm seen at the tool along one axis is a mass m (the effective Cartesian
  mass 1 / (e^T Lambda^-1 e)) held by the servo's stiffness k_s = omega^2 m and damping
  c_s = 2 zeta omega m (exact for the arm's servo K_p = omega^2 M(q0): its Cartesian
  stiffness is omega^2 Lambda). The contact stiffness k_c is in series with the structure
  k_str (sensor, flange, interface): k_e = k_c k_str / (k_c + k_str), with contact
  damping c_e. Then m x'' = k_s (x_d - x) - c_s x' - P, P = k_e x + c_e x', so
  G(s) = P / x_d = k_s (k_e + c_e s) / (m s^2 + (c_s + c_e) s + k_s + k_e);
- ``LPF``: the F/T sensor's digital Butterworth filter.

The static loop gain per cycle is K k_ss with k_ss = k_s k_e / (k_s + k_e) (the servo in
series with the contact). Without dynamics (an infinitely fast servo, no filter) the
loop is x_d[k+1] = x_d[k] + K (F_d - k_ss x_d[k-1]) -- the set-point needs one cycle to
act -- so z^2 - z + K k_ss = 0: stable for K k_ss < 1, without oscillation for
K k_ss < 1/4. The REFERENCES.md rule (< 2, < 1) is the same loop without that cycle.

``python -m oisi_verif.control.loop_analysis [--plot FILE.png] [--json]`` prints the
margins over a contact-stiffness sweep and draws them.
"""

from __future__ import annotations

import argparse
import json
import math
from dataclasses import asdict, dataclass, replace

import control
import numpy as np
from scipy.signal import butter

__all__ = [
    "LoopModel",
    "LoopMargins",
    "loop_transfer",
    "frequency_margins",
    "margins",
    "sweep",
    "stiffness_limit",
    "model_from_arm",
    "plot_sweep",
]


@dataclass(frozen=True)
class LoopModel:
    """Parameters of one axis of the compliant loop (SI).

    ``K`` [m/N per cycle], ``T`` [s], ``m`` [kg], ``omega_s`` [rad/s], ``zeta_s`` [1],
    ``k_str`` [N/m] structure in series with the contact, ``c_e`` [N s/m] contact
    damping, ``delay`` [extra cycles], ``filter_order`` and ``cutoff`` [Hz] of the sensor
    low-pass (order 0: none).
    """

    K: float = 1e-6
    T: float = 1e-3
    m: float = 5.0
    omega_s: float = 2 * math.pi * 20.0
    zeta_s: float = 1.0
    k_str: float = 1e7
    c_e: float = 0.0
    delay: int = 0
    filter_order: int = 2
    cutoff: float = 200.0

    @property
    def k_s(self) -> float:
        """Servo (position-loop) stiffness at the tool [N/m]."""
        return self.omega_s**2 * self.m

    def k_e(self, k_c: float) -> float:
        """Contact in series with the structure [N/m]."""
        return k_c * self.k_str / (k_c + self.k_str)

    def k_ss(self, k_c: float) -> float:
        """Static stiffness from x_d to P: servo, contact and structure in series [N/m]."""
        ke = self.k_e(k_c)
        return self.k_s * ke / (self.k_s + ke)


@dataclass(frozen=True)
class LoopMargins:
    """Margins of the loop at one contact stiffness ``k_c`` [N/m].

    ``gain_margin`` (factor; inf if none), ``phase_margin_deg``, crossover frequencies
    [rad/s] (nan if none), ``stable`` (closed-loop poles inside the unit circle),
    ``max_pole`` (largest closed-loop pole modulus), ``loop_gain_per_cycle`` = K k_ss.
    """

    k_c: float
    gain_margin: float
    phase_margin_deg: float
    w_gain_crossover: float
    w_phase_crossover: float
    stable: bool
    max_pole: float
    loop_gain_per_cycle: float

    @property
    def gain_margin_db(self) -> float:
        return 20.0 * math.log10(self.gain_margin) if math.isfinite(self.gain_margin) else math.inf


def loop_transfer(lm: LoopModel, k_c: float) -> control.TransferFunction:
    """Open-loop transfer L(z) (discrete, sampling time T) at contact stiffness k_c."""
    T = lm.T
    ke = lm.k_e(k_c)
    m, ks = lm.m, lm.k_s
    cs = 2.0 * lm.zeta_s * lm.omega_s * m
    G = control.tf([ks * lm.c_e, ks * ke], [m, cs + lm.c_e, ks + ke])
    Gd = control.c2d(G, T, method="zoh")
    C = control.tf([lm.K], [1.0, -1.0], T)
    D = control.tf([1.0], [1.0] + [0.0] * lm.delay, T) if lm.delay else 1
    L = C * D * Gd
    if lm.filter_order:
        b, a = butter(lm.filter_order, lm.cutoff, fs=1.0 / T)
        L = L * control.tf(b, a, T)
    return L


def frequency_margins(L: control.TransferFunction, n: int = 4000):
    """(gain margin, phase margin [deg], w_gc, w_pc) of a discrete loop from its frequency
    response on a dense log grid up to the Nyquist frequency (crossings interpolated).

    Used instead of ``control.stability_margins``, which misses some crossovers of these
    lightly damped loops; the grid runs from 1e-3 rad/s, far below any crossover here."""
    T = L.dt
    w = np.logspace(-3.0, math.log10(math.pi / T), n)
    with np.errstate(all="ignore"):
        r = np.asarray(L(np.exp(1j * w * T))).reshape(-1)
    mag = np.abs(r)
    ph = np.degrees(np.unwrap(np.angle(r)))
    pm, wgc = math.inf, math.nan
    for i in np.nonzero(np.diff(np.sign(mag - 1.0)))[0]:
        a = (1.0 - mag[i]) / (mag[i + 1] - mag[i])
        phi = ph[i] + a * (ph[i + 1] - ph[i])
        m = (phi + 180.0) % 360.0
        m = m - 360.0 if m > 180.0 else m
        if abs(m) < abs(pm):
            pm, wgc = m, w[i] + a * (w[i + 1] - w[i])
    gm, wpc = math.inf, math.nan
    shifted = (ph + 180.0) / 360.0
    for i in np.nonzero(np.diff(np.floor(shifted)))[0]:
        k = max(math.floor(shifted[i]), math.floor(shifted[i + 1]))
        a = (k - shifted[i]) / (shifted[i + 1] - shifted[i])
        g = 1.0 / (mag[i] + a * (mag[i + 1] - mag[i]))
        if g < gm:
            gm, wpc = g, w[i] + a * (w[i + 1] - w[i])
    return gm, pm, wgc, wpc


def margins(lm: LoopModel, k_c: float) -> LoopMargins:
    """Gain and phase margins, stability and loop gain at contact stiffness k_c [N/m]."""
    L = loop_transfer(lm, k_c)
    gm, pm, wgc, wpc = frequency_margins(L)
    poles = np.asarray(control.poles(control.feedback(L, 1)))
    maxp = float(np.abs(poles).max()) if poles.size else 0.0
    return LoopMargins(
        k_c=float(k_c),
        gain_margin=float(gm),
        phase_margin_deg=float(pm),
        w_gain_crossover=float(wgc),
        w_phase_crossover=float(wpc),
        stable=maxp < 1.0,
        max_pole=maxp,
        loop_gain_per_cycle=lm.K * lm.k_ss(k_c),
    )


def sweep(lm: LoopModel, k_values=None) -> list[LoopMargins]:
    """Margins over contact stiffnesses (default 1e3 .. 1e9 N/m, 49 points)."""
    ks = np.logspace(3, 9, 49) if k_values is None else np.asarray(k_values, dtype=float)
    return [margins(lm, k) for k in ks]


def stiffness_limit(lm: LoopModel, k_lo: float = 1e2, k_hi: float = 1e12) -> float:
    """Smallest contact stiffness [N/m] at which the loop is unstable (bisection in log k);
    inf when it is stable over [k_lo, k_hi]."""
    if margins(lm, k_hi).stable and margins(lm, np.sqrt(k_lo * k_hi)).stable:
        ks = np.logspace(math.log10(k_lo), math.log10(k_hi), 41)
        bad = [k for k in ks if not margins(lm, k).stable]
        if not bad:
            return math.inf
        k_hi = bad[0]
    if not margins(lm, k_lo).stable:
        return k_lo
    a, b = math.log10(k_lo), math.log10(k_hi)
    for _ in range(40):
        c = 0.5 * (a + b)
        if margins(lm, 10**c).stable:
            a = c
        else:
            b = c
    return 10**b


def model_from_arm(
    K: float, axis: int = 2, q=None, omega_s: float = 2 * math.pi * 20.0, zeta_s: float = 1.0, **kw
) -> LoopModel:
    """A :class:`LoopModel` whose mass is the iiwa's effective Cartesian mass at the tool
    along world ``axis`` (0, 1, 2) at ``q`` (default: the arm's default start pose)."""
    import pinocchio as pin

    from ..arm.model import load_arm
    from ..arm.units import DEFAULT_Q0

    arm = load_arm()
    q = np.asarray(DEFAULT_Q0 if q is None else q, dtype=float)
    d = arm.model.createData()
    M = pin.crba(arm.model, d, q)
    M = np.triu(M) + np.triu(M, 1).T
    J = pin.computeFrameJacobian(
        arm.model, d, q, arm.tool_id, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
    )
    Lam_inv = J @ np.linalg.solve(M, J.T)
    m = 1.0 / Lam_inv[axis, axis]
    return LoopModel(K=K, m=float(m), omega_s=omega_s, zeta_s=zeta_s, **kw)


def plot_sweep(results: dict[str, list[LoopMargins]], path) -> None:
    """Gain margin, phase margin and largest closed-loop pole against contact stiffness."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(3, 1, figsize=(7, 8), sharex=True)
    for label, res in results.items():
        k = [r.k_c for r in res]
        ax[0].semilogx(k, [r.gain_margin_db for r in res], label=label)
        ax[1].semilogx(k, [r.phase_margin_deg for r in res], label=label)
        ax[2].semilogx(k, [r.max_pole for r in res], label=label)
    ax[0].set_ylabel("gain margin [dB]")
    ax[1].set_ylabel("phase margin [deg]")
    ax[2].set_ylabel("max |closed-loop pole|")
    ax[2].axhline(1.0, color="k", lw=0.8, ls="--")
    ax[2].set_xlabel("contact stiffness k_c [N/m]")
    for a in ax:
        a.grid(True, which="both", alpha=0.3)
    ax[0].legend()
    fig.suptitle("Compliant docking loop (eqs 6-7), sampled at 1 kHz")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--K_f", type=float, default=1e-6)
    ap.add_argument("--K_c", type=float, default=2e-6)
    ap.add_argument("--k_str", type=float, default=1e7)
    ap.add_argument("--plot", default=None)
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args(argv)
    loops = {
        "z (K_f)": model_from_arm(a.K_f, axis=2, k_str=a.k_str),
        "x (K_c)": model_from_arm(a.K_c, axis=0, k_str=a.k_str),
    }
    res = {name: sweep(lm) for name, lm in loops.items()}
    out = {}
    for name, lm in loops.items():
        worst = min(res[name], key=lambda r: r.gain_margin)
        out[name] = {
            "model": asdict(lm),
            "k_s_N_per_m": lm.k_s,
            "min_gain_margin_db": worst.gain_margin_db,
            "at_k_c_N_per_m": worst.k_c,
            "min_phase_margin_deg": min(
                r.phase_margin_deg for r in res[name] if math.isfinite(r.phase_margin_deg)
            ),
            "all_stable": all(r.stable for r in res[name]),
            "K_max_rigid_contact": _k_max(lm),
        }
    if a.json:
        print(json.dumps(out, indent=2, default=float))
    else:
        for name, o in out.items():
            print(
                f"{name}: m = {o['model']['m']:.2f} kg, k_s = {o['k_s_N_per_m']:.3g} N/m, "
                f"min GM = {o['min_gain_margin_db']:.1f} dB at k_c = "
                f"{o['at_k_c_N_per_m']:.3g} N/m, min PM = {o['min_phase_margin_deg']:.1f} "
                f"deg, stable over 1e3..1e9 N/m: {o['all_stable']}, largest stable K "
                f"(rigid contact): {o['K_max_rigid_contact']:.3g} m/N"
            )
    if a.plot:
        plot_sweep(res, a.plot)
    return 0


def _k_max(lm: LoopModel, k_c: float = 1e12) -> float:
    """Largest gain K [m/N per cycle] keeping the loop stable on a rigid contact."""
    lo, hi = 0.0, 1.0
    while margins(replace(lm, K=hi), k_c).stable:
        hi *= 10.0
    lo = hi / 1e6
    for _ in range(50):
        mid = math.sqrt(lo * hi)
        if margins(replace(lm, K=mid), k_c).stable:
            lo = mid
        else:
            hi = mid
    return lo


if __name__ == "__main__":
    raise SystemExit(main())
