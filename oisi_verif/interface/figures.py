"""Figures of the guide-ring reconstruction, the landing map and the tolerance boundary.

``python -m oisi_verif.interface.figures docs/figures`` renders the geometry figures
of ``docs/interface-geometry.md``; ``--rotation`` adds the rotational tolerance and
``--lightweight`` the lightweight plate's centring study (both run docking trials).
Millimetres and degrees on the axes (edge units).
"""

from __future__ import annotations

import functools
import math
import sys
from contextlib import contextmanager
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.colors import ListedColormap  # noqa: E402

from .design import TABLE_III  # noqa: E402
from .geometry import Face, GuideRing, LightweightPlate  # noqa: E402

FACE_COLOURS = {
    Face.RADIAL: "#d62728",
    Face.CIRCUMFERENTIAL: "#1f77b4",
    Face.GROOVE_RADIAL: "#ff9896",
    Face.GROOVE_CIRCUMFERENTIAL: "#aec7e8",
    Face.CENTRE: "#dddddd",
    Face.OUTSIDE: "#ffffff",
    Face.SLOT: "#9ecae1",
    Face.ISLAND: "#bbbbbb",
    Face.PLATE: "#888888",
    Face.BRIDGE: "#fdd49e",
    Face.SLOT_OUTER: "#c6dbef",
}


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
    ax.pcolormesh(
        X * 1e3, Y * 1e3, F, cmap=cmap, vmin=min(codes) - 0.5, vmax=max(codes) + 0.5, shading="auto"
    )
    mask = (np.hypot(X, Y) >= d.R_i) & (np.hypot(X, Y) <= d.R_o)
    ax.contour(
        X * 1e3,
        Y * 1e3,
        np.where(mask, Z * 1e3, np.nan),
        levels=np.arange(0, d.H * 1e3 + 1, 2.5),
        colors="k",
        linewidths=0.3,
    )
    for th in ring.anti_torsional_angles():
        ax.plot(
            [d.R_i * 1e3 * math.cos(th), d.R_o * 1e3 * math.cos(th)],
            [d.R_i * 1e3 * math.sin(th), d.R_o * 1e3 * math.sin(th)],
            "k-",
            lw=2,
        )
    v = ring.vertices()
    ax.plot(v[:, 0] * 1e3, v[:, 1] * 1e3, "k^", ms=7, label="guide-surface vertices")
    ax.set_aspect("equal")
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("y [mm]")
    handles = [
        plt.Rectangle((0, 0), 1, 1, color=FACE_COLOURS[f])
        for f in (
            Face.RADIAL,
            Face.CIRCUMFERENTIAL,
            Face.GROOVE_RADIAL,
            Face.GROOVE_CIRCUMFERENTIAL,
        )
    ]
    ax.legend(
        handles + [ax.lines[-1]],
        [
            "radial guide (lobe)",
            "circumferential guide (lobe)",
            "groove floor",
            "groove flank",
            "vertices",
        ],
        loc="upper right",
        fontsize=7,
    )
    ax.set_title("planform (black bars: anti-torsional faces)")
    return ax


def plot_profile(ring: GuideRing, ax=None):
    """Unrolled height over theta at R_o, mid radius and R_i, with the seated mate."""
    ax = ax or plt.gca()
    d = ring.design
    th = np.linspace(-math.pi / 4, 3 * math.pi / 4, 2001)
    for r, style in (
        (d.R_o * (1 - 1e-6), "-"),
        (0.5 * (d.R_o + d.R_i), "--"),
        (d.R_i * (1 + 1e-6), ":"),
    ):
        z = ring.height(np.full_like(th, r), th)
        ax.plot(np.degrees(th), z * 1e3, "k" + style, label=f"f(r, theta), r = {r * 1e3:.1f} mm")
        x, y = r * np.cos(th), r * np.sin(th)
        zm = ring.mate_height(x, y, dx=0, dy=0, yaw=0) + 0.6e-3
        ax.plot(np.degrees(th), zm * 1e3, "C3" + style, lw=0.8)
    ax.plot([], [], "C3-", lw=0.8, label="mate (seated, drawn 0.6 mm up)")
    ax.axhline(d.H * 1e3, color="0.7", lw=0.5)
    ax.set_xlabel("theta [deg]")
    ax.set_ylabel("z [mm]")
    ax.set_title(
        f"profile: alpha = {math.degrees(d.alpha):.2f} deg, beta = "
        f"{math.degrees(d.beta):.1f} deg, h = {d.h * 1e3:.1f} mm"
    )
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
    ax.plot_surface(
        Rr * np.cos(Th) * 1e3,
        Rr * np.sin(Th) * 1e3,
        Z * 1e3,
        facecolors=colours,
        rstride=2,
        cstride=2,
        linewidth=0,
        antialiased=False,
        shade=True,
    )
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
    """Planform of the plate (faces), the seated active's vertices and the outline of its
    lobes where they reach below the bridges' top (z = 0), and the vertices at the eq (4)
    offset r_b along x."""
    ax = ax or plt.gca()
    d = ring.design
    ext = plate.outer_radius * 1.05
    X, Y, F, _ = _face_image(plate, ext, n=700)
    codes = sorted(FACE_COLOURS)
    cmap = ListedColormap([FACE_COLOURS[c] for c in codes])
    ax.pcolormesh(
        X * 1e3, Y * 1e3, F, cmap=cmap, vmin=min(codes) - 0.5, vmax=max(codes) + 0.5, shading="auto"
    )
    za = plate.active_height(X, Y, ring=ring)
    ax.contour(X * 1e3, Y * 1e3, za, levels=[0.0], colors="C3", linewidths=0.8)
    c = np.linspace(0, 2 * math.pi, 400)
    ax.plot(
        plate.outer_radius * 1e3 * np.cos(c), plate.outer_radius * 1e3 * np.sin(c), "k-", lw=0.6
    )
    for dx, style, lab in (
        (0.0, "k^", "active vertices, seated"),
        (d.r_b, "r^", "vertices at the offset r_b = R_o - R_i along x"),
    ):
        R, p = plate.mate_transform(dx, 0.0)
        v = ring.vertices() @ R.T + p
        ax.plot(v[:, 0] * 1e3, v[:, 1] * 1e3, style, ms=7, label=lab)
    ax.plot([], [], "C3-", lw=0.8, label="seated lobes below z = 0")
    handles = [
        plt.Rectangle((0, 0), 1, 1, color=FACE_COLOURS[f])
        for f in (Face.ISLAND, Face.SLOT, Face.SLOT_OUTER, Face.BRIDGE, Face.PLATE)
    ]
    names = ["island", "inner wall", "outer wall", "bridge", "land"]
    ax.legend(
        handles + ax.lines[-3:],
        names + [ln.get_label() for ln in ax.lines[-3:]],
        fontsize=7,
        loc="upper right",
        ncol=2,
    )
    ax.set_aspect("equal")
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("y [mm]")
    ax.set_title(
        f"lightweight plate: V-slot R_i {d.R_i * 1e3:.1f} / R_o {d.R_o * 1e3:.1f} / "
        f"{plate.slot_outer_radius * 1e3:.1f} mm, depth {plate.slot_depth * 1e3:.2f} mm;"
        f" bridges {2 * math.degrees(plate.bridge_half_width):.1f} deg wide",
        fontsize=9,
    )
    return ax


def plot_lightweight_section(plate: LightweightPlate, ring: GuideRing, ax=None):
    """Radial section along a lobe axis (y = 0) with the seated active's lower surface:
    conformal on the inner wall outside the relief band, vertex in the V bottom."""
    ax = ax or plt.gca()
    d = ring.design
    x = np.linspace(-plate.outer_radius, plate.outer_radius, 4001)
    zp = plate.height_xy(x, 0 * x)
    ax.fill_between(
        x * 1e3,
        zp * 1e3,
        (zp - plate.thickness) * 1e3,
        color="0.6",
        label=f"plate ({plate.thickness * 1e3:.1f} mm sheet)",
    )
    za = plate.active_height(x, 0 * x, ring=ring)
    on = np.abs(x) <= d.R_o
    ax.plot(x[on] * 1e3, za[on] * 1e3, "C3-", lw=1.0, label="active (lower surface), seated")
    gap = np.where((np.abs(x) >= d.R_i) & on, (za - zp) * 1e3 * 20 + 12.0, np.nan)
    ax.plot(x * 1e3, gap, "C0-", lw=0.8, label="gap active - plate x 20 (offset 12 mm)")
    ax.axhline(12.0, color="C0", lw=0.3)
    for s in (-1, 1):
        ax.axvspan(
            s * d.R_i * 1e3, s * (d.R_i + plate.relief_width) * 1e3, color="C1", alpha=0.15, lw=0
        )
    ax.plot(
        [],
        [],
        "s",
        color="C1",
        alpha=0.3,
        label=f"relief band ({plate.island_relief * 1e3:.1f}"
        f" mm at R_i, {plate.relief_width * 1e3:.0f} mm wide)",
    )
    ax.set_ylim(-plate.slot_depth * 1e3 - 4, 24)
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("z [mm]")
    ax.legend(fontsize=7, loc="upper center", ncol=2)
    ax.set_title("section through two lobe axes (y = 0)", fontsize=9)
    return ax


def plot_lightweight_unrolled(plate: LightweightPlate, ring: GuideRing, ax=None, yaws_deg=(0.0,)):
    """Circumferential section at r = R_o, unrolled over one lobe and its two bridges:
    the bridges' clearance to the seated lobe and the yaw it allows."""
    ax = ax or plt.gca()
    d = ring.design
    th = np.linspace(-math.pi / 4, math.pi / 4, 2001)
    r = d.R_o * (1.0 - 1e-9)
    x, y = r * np.cos(th), r * np.sin(th)
    zp = plate.height_xy(x, y)
    ax.fill_between(
        np.degrees(th),
        zp * 1e3,
        (zp - plate.thickness) * 1e3,
        color="0.6",
        label="plate (bridges at z = 0, slot arc between)",
    )
    for yaw, style in zip(yaws_deg, ("C3-", "C3--", "C3:")):
        za = plate.active_height(x, y, yaw=math.radians(yaw), ring=ring)
        ax.plot(
            np.degrees(th), za * 1e3, style, lw=1.0, label=f"active lobe, seated, yaw {yaw:.2f} deg"
        )
    for a in (-plate.theta_s, plate.theta_s):
        ax.axvline(math.degrees(a), color="k", lw=0.4)
    ax.set_xlabel("theta at r = R_o [deg]")
    ax.set_ylabel("z [mm]")
    ax.set_ylim(-plate.slot_depth * 1e3 - 3, 12)
    ax.legend(fontsize=7, loc="upper center")
    ax.set_title(
        f"at r = R_o: slot arc +-{math.degrees(plate.theta_s):.2f} deg, lobe below "
        f"z = 0 within +-{math.degrees(float(plate.lobe_dip_half_angle(d.R_o))):.2f} deg,"
        f" yaw play +-{math.degrees(plate.yaw_play):.2f} deg",
        fontsize=9,
    )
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
    fig = plt.figure(figsize=(14, 6.4))
    grid = fig.add_gridspec(2, 2, width_ratios=[1, 1.15])
    plot_lightweight(plate, ring, fig.add_subplot(grid[:, 0]))
    plot_lightweight_section(plate, ring, fig.add_subplot(grid[0, 1]))
    plot_lightweight_unrolled(
        plate, ring, fig.add_subplot(grid[1, 1]), yaws_deg=(0.0, math.degrees(plate.yaw_play))
    )
    fig.tight_layout()
    paths.append(out / "interface-lightweight.png")
    fig.savefig(paths[-1], dpi=110)
    plt.close(fig)
    return paths


# ------------------------------------------------- lightweight plate: centring study
@contextmanager
def plate_variant(**overrides):
    """Design study only: within the block the contact model builds
    ``LightweightPlate(design, **overrides)`` instead of the default plate (the contact
    unit has no plate parameters; the study compares the default with the variants the
    doc rejects)."""
    from . import contact

    built = contact.LightweightPlate
    contact.LightweightPlate = functools.partial(LightweightPlate, **overrides)
    try:
        yield
    finally:
        contact.LightweightPlate = built


def _trial_unit(design, dx: float, dy: float, p, t_end: float):
    """The contact unit of a lumped-mount docking trial (:func:`.tolerance.run_trial`'s
    loop, without its stops) after ``t_end`` [s], to look at its contacts."""
    from .tolerance import mount_trial_units

    u, a, ia, iu = mount_trial_units(design, dx, dy, 0.0, p)
    pairs = list(zip(ia, iu))
    for k in range(int(round(t_end / p.step))):
        for i, j in pairs:
            u.v[j] = a.v[i]
        u.do_step(k * p.step, p.step)
        a.do_step(k * p.step, p.step)
    return u


def plate_contacts(model) -> list[tuple[str, np.ndarray, np.ndarray]]:
    """(feature, contact point [m], normal force on the active [N]) of every contact of a
    :class:`~.contact.ContactModel` against the plate at its current pose (Hertz law
    ``K d^n`` without damping and friction; the plate frame is the world)."""
    from .contact_queries import BB_SIZE, plate_query, ring_query

    cp, R, xa = model.contact, model.R, model.x_A
    names_a = [
        n for n, pts in model.ring.crest_edges(cp.edge_spacing, cp.rim_spacing).items() for _ in pts
    ]
    names_c = [
        n
        for n, pts in model.plate.crest_edges(cp.edge_spacing, cp.rim_spacing).items()
        for _ in pts
    ]
    dep, nrm = np.zeros(8), np.zeros((8, 3))
    cd, cn, bb = np.zeros(8), np.zeros((8, 3)), np.zeros(BB_SIZE)
    out = []
    for name, q in zip(names_a, model.pts_a):
        w = R @ q + xa
        for j in range(plate_query(w[0], w[1], w[2], model.gc, dep, nrm, 0, 8, cd, cn, bb)):
            out.append(("active " + name, w, cp.K * dep[j] ** cp.n * nrm[j]))
    for name, q in zip(names_c, model.pts_c):
        loc = R.T @ (q - xa)
        for j in range(ring_query(loc[0], loc[1], loc[2], model.ga, dep, nrm, 0, 8, cd, cn, bb)):
            out.append(("plate " + name, q, -cp.K * dep[j] ** cp.n * (R @ nrm[j])))
    return [c for c in out if np.linalg.norm(c[2]) > 1e-3]


def plot_relief(design=None, ax=None):
    """Why the island is relieved: how far the lobes of a displaced active would reach into
    a conformal inner wall before its vertices land (:func:`.geometry.lobe_interference`),
    against the relief of the default plate."""
    from .geometry import lobe_interference

    ax = ax or plt.gca()
    plate = LightweightPlate(design) if design else LightweightPlate()
    d = plate.design
    r = np.linspace(d.R_i, d.R_o - 0.25e-3, 36)  # at R_o itself the vertex is the wall
    ax.plot(
        (r - d.R_i) * 1e3,
        lobe_interference(d, r) * 1e3,
        "C3o-",
        ms=3,
        label="largest reach of the lobes into a conformal wall (offsets <= r_b)",
    )
    relief = plate.island_piece(r) - LightweightPlate(d, island_relief=0.0).island_piece(r)
    ax.plot((r - d.R_i) * 1e3, -relief * 1e3, "k-", label="relief of the plate")
    ax.axhline(0.0, color="0.5", lw=0.5)
    ax.set_xlabel("r - R_i [mm]")
    ax.set_ylabel("[mm]")
    ax.legend(fontsize=7)
    ax.set_title("inner wall: interference of a displaced active vs relief", fontsize=9)
    return ax


def plot_trap_forces(ax=None, mu: float = 0.3, offset: float = 10.0e-3, t: float = 1.3):
    """Horizontal contact forces on the active at ``t`` [s] of a trial along the diagonal
    (``offset`` [m] at 45 deg, ``mu``) on the plate without relief (e = 0), where it is
    trapped, and on the default plate at the same time."""
    from .tolerance import TrialParams

    ax = ax or plt.gca()
    p = TrialParams(variant="lightweight", model="mount", contact={"mu": mu})
    c = offset / math.sqrt(2.0)
    for relief, colour in ((0.0, "C3"), (None, "C0")):
        kw = {} if relief is None else {"island_relief": relief}
        with plate_variant(**kw):
            u = _trial_unit(TABLE_III, c, c, p, t)
        m = u.model
        label = "e = 0" if relief == 0.0 else "default (relieved)"
        for _name, w, f in plate_contacts(m):
            ax.annotate(
                "",
                xy=((w[0] + f[0] * 2e-3) * 1e3, (w[1] + f[1] * 2e-3) * 1e3),
                xytext=(w[0] * 1e3, w[1] * 1e3),
                arrowprops={"arrowstyle": "->", "color": colour, "lw": 1.2},
            )
            ax.plot(w[0] * 1e3, w[1] * 1e3, "o", color=colour, ms=3)
        x, y = u.get_value("rel.pos.x") * 1e3, u.get_value("rel.pos.y") * 1e3
        ax.plot(
            [],
            [],
            "-",
            color=colour,
            label=f"{label}: active at ({x:.2f}, {y:.2f}) mm, "
            f"{u.get_value('rel.pos.z') * 1e3:.2f} mm above the seat",
        )
    cc = np.linspace(0, 2 * math.pi, 300)
    for rad in (TABLE_III.R_i, TABLE_III.R_o, 2 * TABLE_III.R_o - TABLE_III.R_i):
        ax.plot(rad * 1e3 * np.cos(cc), rad * 1e3 * np.sin(cc), "k-", lw=0.3)
    ax.set_aspect("equal")
    ax.set_xlabel("x [mm] (arrows: horizontal contact force on the active, 2 mm per N)")
    ax.set_ylabel("y [mm]")
    ax.legend(fontsize=7, loc="lower left")
    ax.set_title(f"diagonal offset {offset * 1e3:.0f} mm, mu = {mu}, t = {t} s", fontsize=9)
    return ax


def centring_study(
    mus=(0.0, 0.1, 0.2, 0.25, 0.3),
    mounts=((300.0, 24.0), (100.0, 14.0)),
    variants=(("e = 0", {"island_relief": 0.0}), ("default", {})),
):
    """Simulated boundary [m] along a lobe axis and a diagonal (8 rays) for each plate
    variant, mount lateral stiffness/damping [N/m, N s/m] and mu: ``{(name, k_lat, mu):
    (axis, diagonal)}``."""
    from .tolerance import TrialParams, success_boundary

    out = {}
    for name, kw in variants:
        with plate_variant(**kw):
            for k_lat, c_lat in mounts:
                for mu in mus:
                    # the plate on the simplified lumped-mount model (its k_lat is the
                    # study's variable); the rig's boundaries are in interface/rig_study.py
                    p = TrialParams(
                        variant="lightweight",
                        model="mount",
                        contact={"mu": mu, "k_lat": k_lat, "c_lat": c_lat},
                    )
                    b = success_boundary(TABLE_III, p, rays=8)
                    out[(name, k_lat, mu)] = (float(b.radius[0]), float(b.radius[1]))
    return out


def plot_centring_study(study, ax=None):
    ax = ax or plt.gca()
    names = sorted({k[0] for k in study})
    mounts = sorted({k[1] for k in study}, reverse=True)
    for i, name in enumerate(names):
        for style, k_lat in zip(("-", ":"), mounts):
            mus = sorted(k[2] for k in study if k[0] == name and k[1] == k_lat)
            diag = [study[(name, k_lat, m)][1] * 1e3 for m in mus]
            ax.plot(
                mus, diag, f"C{i}{style}o", ms=4, label=f"diagonal, {name}, k_lat = {k_lat:.0f} N/m"
            )
    axis = [
        study[(names[0], mounts[0], m)][0] * 1e3
        for m in sorted(k[2] for k in study if k[0] == names[0] and k[1] == mounts[0])
    ]
    ax.plot(
        sorted(k[2] for k in study if k[0] == names[0] and k[1] == mounts[0]),
        axis,
        "k^-",
        ms=4,
        label="lobe axis (every variant and mount)",
    )
    ax.axhline(TABLE_III.r_b * 1e3, color="C3", lw=0.8, label=f"eq 4: {TABLE_III.r_b * 1e3:.1f} mm")
    ax.set_xlabel("mu")
    ax.set_ylabel("simulated boundary [mm]")
    ax.legend(fontsize=7)
    ax.set_title("simulated tolerance (8 rays, 2 s trials)", fontsize=9)
    return ax


def render_lightweight_study(outdir: str | Path) -> Path:
    """The centring study of the lightweight plate (docs/interface-geometry.md section 3):
    relief rationale, contact forces of the trap, boundary against mu (runs ~700 trials)."""
    fig, ax = plt.subplots(1, 3, figsize=(17, 5.4), gridspec_kw={"width_ratios": [1, 1.1, 1]})
    plot_relief(ax=ax[0])
    plot_trap_forces(ax=ax[1])
    plot_centring_study(centring_study(), ax=ax[2])
    fig.tight_layout()
    path = Path(outdir) / "interface-lightweight-centring.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_landing_map(
    ring: GuideRing,
    ax=None,
    extent: float | None = None,
    yaw: float = 0.0,
    variant: str = "passive",
    n: int = 401,
):
    """Predicted success (paper's rule) over the offset plane, eq (2)/(4) circle and the
    inscribed circle of the rule."""
    from .landing_map import inscribed_radius, success_grid

    ax = ax or plt.gca()
    d = ring.design
    extent = extent or d.R_o
    x = np.linspace(-extent, extent, n)
    X, Y = np.meshgrid(x, x)
    ok = success_grid(ring, X, Y, yaw, variant=variant)
    ax.pcolormesh(
        X * 1e3,
        Y * 1e3,
        ok,
        cmap=ListedColormap(["#f4a6a6", "#c9e7c1"]),
        shading="auto",
        vmin=0,
        vmax=1,
    )
    c = np.linspace(0, 2 * math.pi, 400)
    r_cf = d.r_a if variant == "passive" else d.r_b
    ax.plot(
        r_cf * 1e3 * np.cos(c),
        r_cf * 1e3 * np.sin(c),
        "k--",
        label=f"closed form {'eq 2' if variant == 'passive' else 'eq 4'}: {r_cf * 1e3:.2f} mm",
    )
    ins = inscribed_radius(ring, variant=variant, yaw=yaw, rays=360)
    ax.plot(
        ins.radius * 1e3 * np.cos(c),
        ins.radius * 1e3 * np.sin(c),
        "b-",
        label=f"landing map inscribed: {ins.radius * 1e3:.2f} mm",
    )
    ax.set_aspect("equal")
    ax.set_xlabel("dx [mm]")
    ax.set_ylabel("dy [mm]")
    ax.legend(fontsize=7, loc="upper right")
    ax.set_title(
        f"landing map ({variant}, yaw {math.degrees(yaw):.0f} deg): green = rule predicts success"
    )
    return ax


def render_landing_figure(outdir: str | Path, ring: GuideRing | None = None) -> Path:
    ring = ring or GuideRing()
    fig, ax = plt.subplots(1, 2, figsize=(12, 5.6))
    plot_landing_map(ring, ax[0])
    plot_landing_map(ring, ax[1], extent=ring.design.R_o * 0.6, variant="lightweight")
    fig.tight_layout()
    path = Path(outdir) / "interface-landing-map.png"
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def render_rotation_figure(
    outdir: str | Path, offsets_mm=(0, 5, 10, 15, 20, 25), k_yaw=(0.5, 2.0, 8.0)
) -> Path:
    """Simulated rotational tolerance of the simplified lumped-mount model against lateral
    offset (along a lobe axis and a groove axis) and, at zero offset, against the mount's
    yaw stiffness; runs the trials. (The rig's yaw capture: interface/rig_study.py.)"""
    from .design import TABLE_III
    from .tolerance import TrialParams, yaw_tolerance, yaw_tolerance_vs_offset

    fig, ax = plt.subplots(1, 2, figsize=(11, 4.2))
    offs = np.asarray(offsets_mm, float) * 1e-3
    for ang, lab in (
        (0.0, "offset along a lobe axis (0 deg)"),
        (math.pi / 4, "offset along a groove axis (45 deg)"),
    ):
        o, y, _ = yaw_tolerance_vs_offset(
            TABLE_III, TrialParams(model="mount"), offsets=offs, angle=ang
        )
        ax[0].plot(o * 1e3, np.degrees(y), "o-", label=lab)
    ax[0].axhline(12.0, color="C3", lw=0.8, label="paper: 12 deg")
    ax[0].set_xlabel("lateral offset [mm]")
    ax[0].set_ylabel("rotational tolerance [deg]")
    ax[0].set_title("simplified model: yaw capture vs offset (k_yaw = 2 N m/rad)")
    ax[0].legend(fontsize=8)
    ys = []
    for k in k_yaw:
        y, _ = yaw_tolerance(
            TABLE_III,
            TrialParams(
                model="mount", contact={"k_yaw": k, "c_yaw": 2 * 0.7 * math.sqrt(k * 1.13e-3)}
            ),
        )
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
    if "--rotation" in sys.argv:  # runs some 150 docking trials
        sys.stdout.write(f"{render_rotation_figure(_out)}\n")
    if "--lightweight" in sys.argv:  # runs some 700 docking trials
        sys.stdout.write(f"{render_lightweight_study(_out)}\n")
