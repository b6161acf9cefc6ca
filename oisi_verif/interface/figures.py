"""Figures of the guide-ring reconstruction, the landing map and the tolerance boundary.

``python -m oisi_verif.interface.figures docs/figures`` renders the geometry figures
of ``docs/interface-geometry.md``. Millimetres and degrees on the axes (edge units).
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.colors import ListedColormap  # noqa: E402

from .geometry import Face, GuideRing, LightweightPlate  # noqa: E402

FACE_COLOURS = {Face.RADIAL: "#d62728", Face.CIRCUMFERENTIAL: "#1f77b4",
                Face.GROOVE_RADIAL: "#ff9896", Face.GROOVE_CIRCUMFERENTIAL: "#aec7e8",
                Face.CENTRE: "#dddddd", Face.OUTSIDE: "#ffffff", Face.SLOT: "#aec7e8",
                Face.ISLAND: "#bbbbbb", Face.PLATE: "#888888"}


def _face_image(obj, extent: float, n: int = 500):
    x = np.linspace(-extent, extent, n)
    X, Y = np.meshgrid(x, x)
    return X, Y, obj.face_xy(X, Y), obj.height_xy(X, Y)


def plot_planform(ring: GuideRing, ax=None):
    """Top view: faces coloured, height contours, vertices, anti-torsional faces."""
    ax = ax or plt.gca()
    d = ring.design
    X, Y, F, Z = _face_image(ring, d.R_o * 1.08)
    codes = sorted(FACE_COLOURS)
    cmap = ListedColormap([FACE_COLOURS[c] for c in codes])
    ax.pcolormesh(X * 1e3, Y * 1e3, F, cmap=cmap, vmin=min(codes) - 0.5, vmax=max(codes) + 0.5,
                  shading="auto")
    mask = (np.hypot(X, Y) >= d.R_i) & (np.hypot(X, Y) <= d.R_o)
    ax.contour(X * 1e3, Y * 1e3, np.where(mask, Z * 1e3, np.nan), levels=np.arange(0, d.H * 1e3 + 1, 2.5),
               colors="k", linewidths=0.3)
    for th in ring.anti_torsional_angles():
        ax.plot([d.R_i * 1e3 * math.cos(th), d.R_o * 1e3 * math.cos(th)],
                [d.R_i * 1e3 * math.sin(th), d.R_o * 1e3 * math.sin(th)], "k-", lw=2)
    v = ring.vertices()
    ax.plot(v[:, 0] * 1e3, v[:, 1] * 1e3, "k^", ms=7, label="guide-surface vertices")
    ax.set_aspect("equal")
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("y [mm]")
    handles = [plt.Rectangle((0, 0), 1, 1, color=FACE_COLOURS[f]) for f in
               (Face.RADIAL, Face.CIRCUMFERENTIAL, Face.GROOVE_RADIAL, Face.GROOVE_CIRCUMFERENTIAL)]
    ax.legend(handles + [ax.lines[-1]], ["radial guide (lobe)", "circumferential guide (lobe)",
                                         "groove floor", "groove flank", "vertices"],
              loc="upper right", fontsize=7)
    ax.set_title("planform (black bars: anti-torsional faces)")
    return ax


def plot_profile(ring: GuideRing, ax=None):
    """Unrolled height over theta at R_o, mid radius and R_i, with the seated mate."""
    ax = ax or plt.gca()
    d = ring.design
    th = np.linspace(-math.pi / 4, 3 * math.pi / 4, 2001)
    for r, style in ((d.R_o * (1 - 1e-6), "-"), (0.5 * (d.R_o + d.R_i), "--"),
                     (d.R_i * (1 + 1e-6), ":")):
        z = ring.height(np.full_like(th, r), th)
        ax.plot(np.degrees(th), z * 1e3, "k" + style, label=f"f(r, theta), r = {r * 1e3:.1f} mm")
        x, y = r * np.cos(th), r * np.sin(th)
        zm = ring.mate_height(x, y, dx=0, dy=0, yaw=0) + 0.6e-3
        ax.plot(np.degrees(th), zm * 1e3, "C3" + style, lw=0.8)
    ax.plot([], [], "C3-", lw=0.8, label="mate (seated, drawn 0.6 mm up)")
    ax.axhline(d.H * 1e3, color="0.7", lw=0.5)
    ax.set_xlabel("theta [deg]")
    ax.set_ylabel("z [mm]")
    ax.set_title(f"profile: alpha = {math.degrees(d.alpha):.2f} deg, beta = "
                 f"{math.degrees(d.beta):.1f} deg, h = {d.h * 1e3:.1f} mm")
    ax.legend(fontsize=7, loc="lower right")
    return ax


def plot_3d(ring: GuideRing, fig=None):
    fig = fig or plt.figure(figsize=(7, 6))
    ax = fig.add_subplot(111, projection="3d")
    d = ring.design
    r = np.linspace(d.R_i, d.R_o, 60)
    th = np.linspace(0, 2 * math.pi, 721)
    Rr, Th = np.meshgrid(r, th)
    Z = ring.height(Rr, Th)
    F = ring.face(Rr, Th)
    colours = np.empty(F.shape + (4,))
    for code, col in FACE_COLOURS.items():
        colours[F == code] = matplotlib.colors.to_rgba(col)
    ax.plot_surface(Rr * np.cos(Th) * 1e3, Rr * np.sin(Th) * 1e3, Z * 1e3, facecolors=colours,
                    rstride=2, cstride=2, linewidth=0, antialiased=False, shade=True)
    v = ring.vertices()
    ax.scatter(v[:, 0] * 1e3, v[:, 1] * 1e3, v[:, 2] * 1e3, color="k", s=20)
    ax.set_box_aspect((1, 1, 0.35))
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("y [mm]")
    ax.set_zlabel("z [mm]")
    ax.view_init(35, -60)
    ax.set_title("passive guide ring (reconstruction)")
    return fig


def plot_lightweight(plate: LightweightPlate, ring: GuideRing, ax=None):
    ax = ax or plt.gca()
    d = ring.design
    ext = plate.slot_outer_radius * 1.1
    X, Y, F, _ = _face_image(plate, ext)
    codes = sorted(FACE_COLOURS)
    cmap = ListedColormap([FACE_COLOURS[c] for c in codes])
    ax.pcolormesh(X * 1e3, Y * 1e3, F, cmap=cmap, vmin=min(codes) - 0.5, vmax=max(codes) + 0.5,
                  shading="auto")
    # active's vertices seated and at the eq (4) limit along x
    for dx, style, lab in ((0.0, "k^", "active vertices, seated"),
                           (d.R_o - d.R_i, "r^", "offset r_b = R_o - R_i along x")):
        R, p = plate.mate_transform(dx, 0.0)
        v = ring.vertices() @ R.T + p
        ax.plot(v[:, 0] * 1e3, v[:, 1] * 1e3, style, ms=7, label=lab)
        c = np.linspace(0, 2 * math.pi, 200)
        ax.plot((p[0] + d.R_o * np.cos(c)) * 1e3, (p[1] + d.R_o * np.sin(c)) * 1e3,
                style[0] + "-", lw=0.6)
    ax.set_aspect("equal")
    ax.legend(fontsize=7, loc="upper right")
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("y [mm]")
    ax.set_title(f"lightweight plate: island R_i = {plate.island_radius * 1e3:.1f} mm, slot to "
                 f"{plate.slot_outer_radius * 1e3:.1f} mm, depth {plate.slot_depth * 1e3:.1f} mm")
    return ax


def plot_lightweight_section(plate: LightweightPlate, ring: GuideRing, ax=None):
    """Section y = 0 through the plate with the seated active ring (lobes on the x axis)."""
    ax = ax or plt.gca()
    d = ring.design
    x = np.linspace(-plate.slot_outer_radius * 1.1, plate.slot_outer_radius * 1.1, 2001)
    ax.fill_between(x * 1e3, plate.height_xy(x, 0 * x) * 1e3, -plate.slot_depth * 1e3 - 5,
                    color="0.7", step="mid", label="plate")
    R, p = plate.seated_transform()
    r = np.abs(x)
    on = (r >= d.R_i) & (r <= d.R_o)
    za = p[2] - ring.height(r, np.where(x >= 0, 0.0, math.pi))
    ax.plot(x[on] * 1e3, za[on] * 1e3, "C3.", ms=1.5, label="active ring (lower surface), seated")
    ax.set_aspect("equal")
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("z [mm]")
    ax.legend(fontsize=7)
    ax.set_title("lightweight: section through two lobes")
    return ax


def render_geometry_figures(outdir: str | Path, ring: GuideRing | None = None) -> list[Path]:
    """Write the geometry figures of the doc into ``outdir``; return the paths."""
    out = Path(outdir)
    out.mkdir(parents=True, exist_ok=True)
    ring = ring or GuideRing()
    plate = LightweightPlate(ring.design)
    paths = []
    fig, ax = plt.subplots(1, 2, figsize=(13, 5.6), gridspec_kw={"width_ratios": [1, 1.3]})
    plot_planform(ring, ax[0])
    plot_profile(ring, ax[1])
    fig.tight_layout()
    paths.append(out / "interface-ring.png")
    fig.savefig(paths[-1], dpi=110)
    plt.close(fig)
    fig = plot_3d(ring)
    paths.append(out / "interface-ring-3d.png")
    fig.savefig(paths[-1], dpi=110)
    plt.close(fig)
    fig, ax = plt.subplots(1, 2, figsize=(13, 5.6))
    plot_lightweight(plate, ring, ax[0])
    plot_lightweight_section(plate, ring, ax[1])
    fig.tight_layout()
    paths.append(out / "interface-lightweight.png")
    fig.savefig(paths[-1], dpi=110)
    plt.close(fig)
    return paths


def plot_landing_map(ring: GuideRing, ax=None, extent: float | None = None, yaw: float = 0.0,
                     variant: str = "passive", n: int = 401):
    """Predicted success (paper's rule) over the offset plane, eq (2)/(4) circle and the
    inscribed circle of the rule."""
    from .landing_map import inscribed_radius, success_grid

    ax = ax or plt.gca()
    d = ring.design
    extent = extent or d.R_o
    x = np.linspace(-extent, extent, n)
    X, Y = np.meshgrid(x, x)
    ok = success_grid(ring, X, Y, yaw, variant=variant)
    ax.pcolormesh(X * 1e3, Y * 1e3, ok, cmap=ListedColormap(["#f4a6a6", "#c9e7c1"]),
                  shading="auto", vmin=0, vmax=1)
    c = np.linspace(0, 2 * math.pi, 400)
    r_cf = d.r_a if variant == "passive" else d.r_b
    ax.plot(r_cf * 1e3 * np.cos(c), r_cf * 1e3 * np.sin(c), "k--",
            label=f"closed form {'eq 2' if variant == 'passive' else 'eq 4'}: {r_cf * 1e3:.2f} mm")
    ins = inscribed_radius(ring, variant=variant, yaw=yaw, rays=360)
    ax.plot(ins.radius * 1e3 * np.cos(c), ins.radius * 1e3 * np.sin(c), "b-",
            label=f"landing map inscribed: {ins.radius * 1e3:.2f} mm")
    ax.set_aspect("equal")
    ax.set_xlabel("dx [mm]")
    ax.set_ylabel("dy [mm]")
    ax.legend(fontsize=7, loc="upper right")
    ax.set_title(f"landing map ({variant}, yaw {math.degrees(yaw):.0f} deg): green = rule predicts success")
    return ax


def render_landing_figure(outdir: str | Path, ring: GuideRing | None = None) -> Path:
    ring = ring or GuideRing()
    fig, ax = plt.subplots(1, 2, figsize=(12, 5.6))
    plot_landing_map(ring, ax[0])
    plot_landing_map(ring, ax[1], extent=ring.design.R_o * 1.4, variant="lightweight")
    fig.tight_layout()
    path = Path(outdir) / "interface-landing-map.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def render_rotation_figure(outdir: str | Path, offsets_mm=(0, 5, 10, 15, 20, 25),
                           k_yaw=(0.5, 2.0, 8.0)) -> Path:
    """Simulated rotational tolerance against lateral offset (along a lobe axis and a groove
    axis) and, at zero offset, against the mount's yaw stiffness; runs the trials."""
    from .design import TABLE_III
    from .tolerance import TrialParams, yaw_tolerance, yaw_tolerance_vs_offset

    fig, ax = plt.subplots(1, 2, figsize=(11, 4.2))
    offs = np.asarray(offsets_mm, float) * 1e-3
    for ang, lab in ((0.0, "offset along a lobe axis (0 deg)"),
                     (math.pi / 4, "offset along a groove axis (45 deg)")):
        o, y, _ = yaw_tolerance_vs_offset(TABLE_III, TrialParams(), offsets=offs, angle=ang)
        ax[0].plot(o * 1e3, np.degrees(y), "o-", label=lab)
    ax[0].axhline(12.0, color="C3", lw=0.8, label="paper: 12 deg")
    ax[0].set_xlabel("lateral offset [mm]")
    ax[0].set_ylabel("rotational tolerance [deg]")
    ax[0].set_title("yaw capture vs offset (k_yaw = 2 N m/rad)")
    ax[0].legend(fontsize=8)
    ys = []
    for k in k_yaw:
        y, _ = yaw_tolerance(TABLE_III, TrialParams(contact={
            "k_yaw": k, "c_yaw": 2 * 0.7 * math.sqrt(k * 1.13e-3)}))
        ys.append(math.degrees(y))
    ax[1].semilogx(k_yaw, ys, "o-")
    ax[1].axhline(12.0, color="C3", lw=0.8)
    ax[1].set_xlabel("mount yaw stiffness k_yaw [N m/rad]")
    ax[1].set_ylabel("rotational tolerance at zero offset [deg]")
    ax[1].set_title("yaw capture vs mount yaw stiffness")
    fig.tight_layout()
    path = Path(outdir) / "interface-rotation.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


if __name__ == "__main__":  # pragma: no cover
    _out = sys.argv[1] if len(sys.argv) > 1 else "docs/figures"
    for p in render_geometry_figures(_out) + [render_landing_figure(_out)]:
        sys.stdout.write(f"{p}\n")
    if "--rotation" in sys.argv:       # runs some 150 docking trials
        sys.stdout.write(f"{render_rotation_figure(_out)}\n")
