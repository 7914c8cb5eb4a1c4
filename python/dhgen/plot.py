"""dhgen.plot: the figures of the command line, drawn with matplotlib from the same data.

Each function returns a matplotlib Figure (save it with fig.savefig("x.png"); a notebook shows
it). matplotlib (Debian's python3-matplotlib) is imported only when a function is called, so
``import dhgen`` never needs it.

    import dhgen, dhgen.plot
    arm = dhgen.load("puma560")
    dhgen.plot.arm(arm, [0, -0.5, 0.8, 0, 0.4, 0])                         # the arm at q
    dhgen.plot.ellipses(arm, points=[[0.3, 0.1, 0.2], [0.4, 0.1, 0.2]])   # at task points
    m = arm.map(radii=(0.1, 0.45, 30), angles=72)
    dhgen.plot.heat(m, "kappa_r"); dhgen.plot.ellipses(arm, map=m)
    dhgen.plot.trajectory(arm.energy(from_=..., to=..., time=1.0, series=True))

Units are the module's: m, rad, s, N m, W, J.
"""
from typing import Any, Dict, Optional, Sequence

import numpy as np

__all__ = ["arm", "ellipses", "heat", "trajectory"]


def _figure(three_d: bool = False):
    # A Figure of its own, not pyplot's: nothing global, no window; savefig draws it with Agg
    # and a notebook shows it.
    from matplotlib.figure import Figure

    fig = Figure(figsize=(6.4, 4.8))
    ax = fig.add_subplot(projection="3d") if three_d else fig.add_subplot()
    return fig, ax


def arm(arm: Any, q: Sequence[float], plane: Optional[str] = None):
    """The arm at q (n joint values, rad or m) as the polyline of its DH frame origins, from
    the base origin to the end point (m). An arm whose frames all lie in the plane z = 0 (a
    planar arm) is drawn in that plane, any other in 3D; plane="xy", "xz" or "yz" draws
    the projection on that plane instead."""
    frames = arm.frames(np.asarray(q, dtype=float))
    points = np.vstack([np.zeros(3), frames[:, :3, 3]])
    flat = np.abs(points[:, 2]).max() <= 1e-12 * max(1.0, np.abs(points).max())
    if plane is None and not flat:
        fig, ax = _figure(three_d=True)
        ax.plot(points[:, 0], points[:, 1], points[:, 2], "-o", color="C0", lw=2.5, ms=5)
        ax.scatter(*points[0], color="k", marker="s", s=40, label="base")
        ax.scatter(*points[-1], color="C3", s=40, zorder=3, label="end point")
        reach = np.abs(points).max() * 1.1 or 1.0
        ax.set_xlim(-reach, reach), ax.set_ylim(-reach, reach), ax.set_zlim(-reach, reach)
        ax.set_xlabel("x (m)"), ax.set_ylabel("y (m)"), ax.set_zlabel("z (m)")
    else:
        a, b = ("xyz".index(plane[0]), "xyz".index(plane[1])) if plane else (0, 1)
        fig, ax = _figure()
        ax.plot(points[:, a], points[:, b], "-o", color="C0", lw=2.5, ms=5)
        ax.plot(points[0, a], points[0, b], "s", color="k", ms=7, label="base")
        ax.plot(points[-1, a], points[-1, b], "o", color="C3", ms=7, label="end point")
        ax.set_aspect("equal"), ax.grid(True, alpha=0.3)
        ax.set_xlabel("xyz"[a] + " (m)"), ax.set_ylabel("xyz"[b] + " (m)")
    ax.set_title(f"{arm.name} at q = [" + ", ".join(f"{v:.3g}" for v in q) + "]")
    ax.legend(loc="best")
    return fig


def _ellipse_outline(centre, major, minor, angle, scale):
    t = np.linspace(0, 2 * np.pi, 73)
    c, s = np.cos(angle), np.sin(angle)
    x, y = scale * major * np.cos(t), scale * minor * np.sin(t)
    return centre[0] + c * x - s * y, centre[1] + s * x + c * y


def _from_points(arm, points, kind, branch):
    """Points, (major, minor, angle) and centre shift of each point's ellipse in the task's
    first two rows: for three rows the ellipsoid's shadow on that plane (the singular values
    and vectors of the 2 x 3 matrix whose columns are its semi-axes' projections). The shift
    is the acceleration ellipse's centre -J M^-1 g (arm.ellipse's acceleration "center", as
    `dhgen ellipse` prints it; docs/methods.md section 6), zero for velocity."""
    rows = []
    for p in np.atleast_2d(np.asarray(points, dtype=float)):
        report = arm.ellipse(point=p, branch=branch) if branch else arm.ellipse(point=p)
        e = report[kind]
        shadow = np.asarray(e["axes"], dtype=float)[:, :2].T * np.asarray(e["semi_axes"], dtype=float)
        u, sigma, _ = np.linalg.svd(shadow)
        shift = np.asarray(e["center"], dtype=float)[:2] if kind == "acceleration" else np.zeros(2)
        rows.append((p[:2], sigma[0], sigma[1], np.arctan2(u[1, 0], u[0, 0]), shift))
    return rows


def _plane_columns(columns, values):
    """The two of x, y, z that vary most over a map: its plane's coordinates."""
    spread = [np.ptp(values[:, columns.index(c)]) for c in "xyz"]
    first, second = sorted(np.argsort(spread)[-2:])
    return "xyz"[first], "xyz"[second]


def _from_map(m, kind, every):
    """The same from a map's columns: the shape's, and acc_center_<axis> of the plane's two
    axes for the acceleration ellipse's centre."""
    columns, values = m["columns"], m["values"]
    e = "vel" if kind == "velocity" else "acc"
    names = ([e + "_major", e + "_minor", e + "_angle"] if e + "_angle" in columns
             else [e + "_plane_major", e + "_plane_minor", e + "_plane_angle"])
    a, b = _plane_columns(columns, values)
    centre = None
    if kind == "acceleration":
        missing = [c for c in (a, b) if "acc_center_" + c not in columns]
        if missing:
            raise ValueError("ellipses: the map has no acc_center_%s column (the acceleration "
                             "ellipses' centres): make it again with arm.map" % missing[0])
        centre = [columns.index("acc_center_" + c) for c in (a, b)]
    rows = []
    for v in values[::every]:
        if not v[columns.index("reachable")] or v[columns.index("singular")]:
            continue
        rows.append((v[[columns.index(a), columns.index(b)]],
                     *(v[columns.index(n)] for n in names),
                     v[centre] if centre else np.zeros(2)))
    return rows, (a, b)


def ellipses(arm: Any, points: Optional[Sequence[Sequence[float]]] = None,
             map: Optional[Dict[str, Any]] = None, kind: str = "velocity",
             branch: str = "", scale: Optional[float] = None, every: int = 1):
    """Velocity (kind="velocity", semi-axes in m/s per unit |qd|) or acceleration
    (kind="acceleration", m/s^2 per unit |tau~|) ellipses of the arm at task points (K points
    of its task rows, m; the IK branch as arm.ellipse takes it), or at the reachable,
    non-singular points of a map (the dict of arm.map; every k-th point with every=k), drawn
    in the task's first two rows (a map's own plane; of a three-row task the ellipsoids'
    shadows on it). An acceleration ellipse is displaced by gravity: drawn about its centre
    -J M^-1 g (the "center" of `dhgen ellipse --json`, a map's acc_center_ columns;
    docs/methods.md section 6), a line from the point to it. Everything is scaled by `scale`
    (m drawn per m/s or m/s^2; default: the largest ellipse with its shift spans a fifth of
    the points' extent); the title says the scale."""
    if (points is None) == (map is None):
        raise ValueError("ellipses: give exactly one of points and map")
    if kind not in ("velocity", "acceleration"):
        raise ValueError(f"ellipses: kind {kind!r}; expected 'velocity' or 'acceleration'")
    if map is not None:
        rows, labels = _from_map(map, kind, every)
    else:
        rows, labels = _from_points(arm, points, kind, branch), ("x", "y")
    if not rows:
        raise ValueError("ellipses: no reachable, non-singular point to draw")
    centres = np.array([r[0] for r in rows])
    extent = max(np.ptp(centres[:, 0]), np.ptp(centres[:, 1])) or 0.1
    largest = max(r[1] + np.linalg.norm(r[4]) for r in rows)
    if scale is None:
        scale = 0.2 * extent / (2 * largest) if largest > 0 else 1.0
    fig, ax = _figure()
    for point, major, minor, angle, shift in rows:
        centre = point + scale * shift
        ax.plot(*_ellipse_outline(centre, major, minor, angle, scale), color="C0", lw=1,
                gid="ellipse")
        if kind == "acceleration":
            ax.plot([point[0], centre[0]], [point[1], centre[1]], color="C2", lw=0.8)
    ax.plot(centres[:, 0], centres[:, 1], ".", color="C3", ms=3)
    # Equal scales by widening the limits, not by narrowing the box: points along a line
    # keep a readable plot.
    ax.set_aspect("equal", adjustable="datalim"), ax.grid(True, alpha=0.3)
    ax.set_xlabel(labels[0] + " (m)"), ax.set_ylabel(labels[1] + " (m)")
    shifted = "\ncentres shifted by -J M^-1 g (gravity), as the semi-axes" if kind == "acceleration" else ""
    ax.set_title(f"{arm.name}: {kind} ellipses (semi-axes x {scale:.3g}){shifted}")
    return fig


def heat(map: Dict[str, Any], column: str = "kappa_r"):
    """A map's column (the dict of arm.map; a name of map["columns"], its unit in
    map["units"]) over the map's plane, NaN (unreachable) left blank."""
    columns, values = map["columns"], map["values"]
    if column not in columns:
        raise ValueError(f"heat: no column {column!r}; the map has {', '.join(columns)}")
    a, b = _plane_columns(columns, values)
    x, y, z = (values[:, columns.index(c)] for c in (a, b, column))
    fig, ax = _figure()
    shown = np.isfinite(z)
    image = ax.tricontourf(x[shown], y[shown], z[shown], levels=24, cmap="viridis")
    unit = map.get("units", {}).get(column, "") if isinstance(map.get("units"), dict) else ""
    fig.colorbar(image, ax=ax, label=column + (f" ({unit})" if unit else ""))
    ax.set_aspect("equal")
    ax.set_xlabel(a + " (m)"), ax.set_ylabel(b + " (m)")
    ax.set_title(f"{column} over the map")
    return fig


def trajectory(energy_result: Dict[str, Any]):
    """Torques (N m or N), power (W) and cumulative energy (J) against time (s) of a motion:
    the dict of arm.energy(..., series=True), whose 'series' are the columns of the command
    line's trajectory.csv."""
    if "series" not in energy_result:
        raise ValueError("trajectory: the result has no 'series'; call arm.energy(..., series=True)")
    s = energy_result["series"]
    from matplotlib.figure import Figure

    fig = Figure(figsize=(6.4, 7.2))
    top, middle, bottom = fig.subplots(3, 1, sharex=True)
    t = s["t"]
    for name in [c for c in s if c.startswith("tau") and not c.startswith(("tau_static", "tau_inertial"))]:
        top.plot(t, s[name], label=name)
    top.set_ylabel("torque (N m)"), top.legend(fontsize="small", ncol=3)
    for name in [c for c in s if c.startswith("p") and c[1:].isdigit()]:
        middle.plot(t, s[name], label=name, lw=1)
    middle.plot(t, s["P"], color="k", lw=1.5, label="P")
    middle.set_ylabel("power (W)"), middle.legend(fontsize="small", ncol=4)
    bottom.plot(t, s["E_cumulative"], color="C3")
    bottom.set_ylabel("energy (J)"), bottom.set_xlabel("t (s)")
    for ax in (top, middle, bottom):
        ax.grid(True, alpha=0.3)
    top.set_title(f"E = {energy_result['E']:.4g} J ({energy_result['power']} power)")
    fig.tight_layout()
    return fig
