#!/usr/bin/python3
"""Draws the data files that `helix plot` writes. It computes nothing about the robot: every
point, axis, length and distance comes from the C++ core through the JSON file.

Usage: helix_plot.py robot|ellipsoid|reach|compare|traj|path DATA.json OUT_PREFIX  (writes .png and .svg)

Run it with Debian's /usr/bin/python3 (python3-matplotlib); a pyenv python3 on PATH usually
lacks matplotlib.
"""
import json
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from mpl_toolkits.mplot3d import proj3d  # noqa: E402
from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # noqa: E402

plt.rcParams.update({"font.size": 10, "axes.titlesize": 11, "legend.fontsize": 9,
                     "svg.fonttype": "none"})

AXIS_COLOURS = ("tab:red", "tab:green", "tab:blue")  # x, y, z of every triad
SCREW_COLOUR = "darkorchid"
LINK_COLOUR = "dimgray"


# ---- small geometry helpers (plain lists: matplotlib only needs coordinates) -------------------

def add(a, b, s=1.0):
    return [a[i] + s * b[i] for i in range(3)]


def column(R, k):
    return [R[0][k], R[1][k], R[2][k]]


def norm(a):
    return math.sqrt(sum(x * x for x in a))


def set_equal_3d(ax, points, margin=0.08):
    """Equal scale on x, y and z: a cube around all drawn points."""
    lo = [min(p[i] for p in points) for i in range(3)]
    hi = [max(p[i] for p in points) for i in range(3)]
    half = max(hi[i] - lo[i] for i in range(3)) / 2 + margin
    centre = [(lo[i] + hi[i]) / 2 for i in range(3)]
    ax.set_xlim(centre[0] - half, centre[0] + half)
    ax.set_ylim(centre[1] - half, centre[1] + half)
    ax.set_zlim(centre[2] - half, centre[2] + half)
    ax.set_box_aspect((1, 1, 1))


def label_axes(ax, frame, unit="m", symbol=None):
    names = symbol or ("x", "y", "z")
    ax.set_xlabel(f"{names[0]}$_{{{frame}}}$ ({unit})")
    ax.set_ylabel(f"{names[1]}$_{{{frame}}}$ ({unit})")
    ax.set_zlabel(f"{names[2]}$_{{{frame}}}$ ({unit})")


def draw_triad(ax, origin, R, length, width, label=None, alpha=1.0):
    for k in range(3):
        tip = add(origin, column(R, k), length)
        ax.plot([origin[0], tip[0]], [origin[1], tip[1]], [origin[2], tip[2]],
                color=AXIS_COLOURS[k], linewidth=width, alpha=alpha)
    if label:
        ax.text(origin[0], origin[1], origin[2] - 0.03, label, fontsize=10, fontweight="bold",
                ha="center", va="top")


def place_labels(fig, ax, labels, reserved, **style):
    """Draws 3D-anchored labels where they overlap no other label: each at its anchor's place on
    the picture, or moved by the smallest screen offset that clears the others by 22 pixels (joint
    origins that coincide or sit behind one another stacked their labels). `reserved`: anchors
    of labels already drawn (the frames'). Call once the view and the limits are set."""
    fig.canvas.draw()

    def screen(p):
        x, y, _ = proj3d.proj_transform(p[0], p[1], p[2], ax.get_proj())
        return ax.transData.transform((x, y))

    placed = [screen(p) for p in reserved]
    offsets = [(0, 0)] + [(dx * r, dy * r) for r in (16, 32, 48) for dx, dy in
                          ((0, 1), (0, -1), (1, 0), (-1, 0), (1, 1), (-1, 1), (1, -1), (-1, -1))]
    to_axes = ax.transAxes.inverted()
    for text, anchor in labels:
        at = screen(anchor)
        for dx, dy in offsets:
            candidate = (at[0] + dx, at[1] + dy)
            if all(math.hypot(candidate[0] - q[0], candidate[1] - q[1]) >= 22 for q in placed):
                break
        placed.append(candidate)
        x, y = to_axes.transform(candidate)
        ax.text2D(x, y, text, transform=ax.transAxes, ha="center", va="center", **style)


def arm_points(arm):
    return [arm["base"]["origin"]] + [j["origin"] for j in arm["joints"]] + [arm["tool"]["origin"]]


def draw_links(ax, arm, colour=LINK_COLOUR, width=4.0, alpha=1.0, label=None):
    pts = arm_points(arm)
    ax.plot([p[0] for p in pts], [p[1] for p in pts], [p[2] for p in pts], color=colour,
            linewidth=width, alpha=alpha, solid_capstyle="round", label=label)
    ax.scatter([p[0] for p in pts[1:-1]], [p[1] for p in pts[1:-1]], [p[2] for p in pts[1:-1]],
               color=colour, s=18 * width / 4, alpha=alpha, depthshade=False)


def save(fig, prefix):
    fig.savefig(prefix + ".png", dpi=100)
    fig.savefig(prefix + ".svg")
    plt.close(fig)


def plane_text(wall):
    """'z = 0.29 m' or '0.71x - 0.71z = -0.354 m': the wall's equation with zero terms left out."""
    terms = ""
    for c, name in zip(wall["normal"], "xyz"):
        if abs(c) < 1e-9:
            continue
        coef = "" if abs(abs(c) - 1) < 1e-9 else f"{abs(c):.3g}"
        sign = ("-" if c < 0 else "") if not terms else (" - " if c < 0 else " + ")
        terms += f"{sign}{coef}{name}"
    return f"{terms} = {wall['offset']:.3g} m"


def fmt(x, digits=3):
    if x is None:
        return "inf"
    return f"{x:.{digits}g}"


# ---- robot: links, frames and screw axes ----------------------------------------------------------

def plot_robot(d, prefix):
    arm = d["arm"]
    frame = d["frame"]
    letter = "S" if d["form"] == "space" else "B"
    fig = plt.figure(figsize=(12, 8))
    ax = fig.add_axes([-0.04, 0.0, 0.76, 0.93], projection="3d")

    draw_links(ax, arm)
    pts = arm_points(arm)
    screw_labels = []
    for i, j in enumerate(arm["joints"]):
        o = j["origin"]
        draw_triad(ax, o, j["R"], 0.07, 1.5)
        w = j["omega"]
        ax.quiver(o[0], o[1], o[2], w[0], w[1], w[2], length=0.16, color=SCREW_COLOUR,
                  linewidth=2.0, arrow_length_ratio=0.25)
        tip = add(o, w, 0.19)
        pts.append(tip)
        screw_labels.append((f"{letter}{i + 1}", tip))
    base, tool = arm["base"], arm["tool"]
    draw_triad(ax, base["origin"], base["R"], 0.12, 3.0, "{s} base")
    draw_triad(ax, tool["origin"], tool["R"], 0.12, 3.0, "{b} tool")
    for f in (base, tool):
        for k in range(3):
            pts.append(add(f["origin"], column(f["R"], k), 0.12))
    set_equal_3d(ax, pts)
    label_axes(ax, frame)
    ax.view_init(elev=22, azim=-62)
    frame_labels = [(f["origin"][0], f["origin"][1], f["origin"][2] - 0.03) for f in (base, tool)]
    place_labels(fig, ax, screw_labels, frame_labels, color=SCREW_COLOUR, fontsize=10, fontweight="bold")

    handles = [Line2D([], [], color=LINK_COLOUR, linewidth=4, marker="o", label="links between joint origins"),
               Line2D([], [], color=SCREW_COLOUR, linewidth=2,
                      label=f"screw axis $\\omega$ of {letter}$_i$(q), at joint i"),
               Line2D([], [], color=AXIS_COLOURS[0], linewidth=2, label="frame x axis"),
               Line2D([], [], color=AXIS_COLOURS[1], linewidth=2, label="frame y axis"),
               Line2D([], [], color=AXIS_COLOURS[2], linewidth=2, label="frame z axis")]
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(0.0, 1.0))

    # The twists themselves, as the numbers the C++ core computed (rows [omega; v]).
    where = "space frame {s}" if frame == "s" else "tool frame {b}"
    lines = [f"{letter}$_i$(q) = [$\\omega$; v] in the {where}", "(v in m; thin triads: link frames)", ""]
    for i, j in enumerate(arm["joints"]):
        w = ", ".join(f"{x:+.2f}" for x in j["omega"])
        v = ", ".join(f"{x:+.3f}" for x in j["v"])
        lines.append(f"{letter}{i + 1} ({j['name']}):  $\\omega$ [{w}]")
        lines.append(f"{'':14}v [{v}]")
    tp = ", ".join(f"{x:.3f}" for x in tool["origin"])
    lines += ["", f"tool '{tool['name']}' origin:", f"  [{tp}] m"]
    fig.text(0.68, 0.85, "\n".join(lines), fontsize=9.5, family="monospace", va="top")
    fig.suptitle(d["title"], fontsize=12)
    save(fig, prefix)


# ---- manipulability ellipsoids ---------------------------------------------------------------------

def plot_ellipsoid(d, prefix):
    frame = d["frame"]
    fig = plt.figure(figsize=(13, 6.8))
    for n, panel in enumerate(d["panels"]):
        ax = fig.add_subplot(1, 2, n + 1, projection="3d")
        L = panel["lengths"]
        A = panel["axes"]  # columns are the principal directions
        steps_u, steps_v = 40, 20
        X, Y, Z = [], [], []
        for a in range(steps_v + 1):
            phi = math.pi * a / steps_v
            row = ([], [], [])
            for b in range(steps_u + 1):
                th = 2 * math.pi * b / steps_u
                s = (math.sin(phi) * math.cos(th), math.sin(phi) * math.sin(th), math.cos(phi))
                for r in range(3):
                    row[r].append(sum(A[r][k] * L[k] * s[k] for k in range(3)))
            X.append(row[0]); Y.append(row[1]); Z.append(row[2])
        ax.plot_surface(_arr(X), _arr(Y), _arr(Z), color="lightsteelblue", alpha=0.35, linewidth=0.3,
                        edgecolor="steelblue", rstride=1, cstride=1)
        colours = ("tab:orange", "tab:purple", "tab:cyan")  # smallest, middle, largest axis
        pts = [[0, 0, 0]]
        handles = []
        for k in (2, 1, 0):
            e = column(A, k)
            p = [e[i] * L[k] for i in range(3)]
            ax.plot([-p[0], p[0]], [-p[1], p[1]], [-p[2], p[2]], color=colours[k], linewidth=2.5)
            pts += [p, [-x for x in p]]
            dirn = ", ".join(f"{x:+.2f}" for x in e)
            handles.append(Line2D([], [], color=colours[k], linewidth=2.5,
                                  label=f"semi-axis {L[k]:.3g} {panel['unit']} along [{dirn}]"))
        # A singular ellipsoid is flat: keep a scale so the cube is not collapsed.
        extent = max(L)
        pts += [[extent, 0, 0], [-extent, 0, 0], [0, extent, 0], [0, -extent, 0], [0, 0, extent], [0, 0, -extent]]
        set_equal_3d(ax, pts, margin=0.05 * extent)
        sym = ("$\\omega_x$", "$\\omega_y$", "$\\omega_z$") if panel["name"] == "angular" else ("$v_x$", "$v_y$", "$v_z$")
        ax.set_xlabel(f"{sym[0]} in {{{frame}}} ({panel['unit']})")
        ax.set_ylabel(f"{sym[1]} in {{{frame}}} ({panel['unit']})")
        ax.set_zlabel(f"{sym[2]} in {{{frame}}} ({panel['unit']})")
        ax.view_init(elev=20, azim=-55)
        kind = "Angular" if panel["name"] == "angular" else "Linear"
        state = " (singular: flat)" if panel["singular"] else ""
        ax.set_title(f"{kind} velocity ellipsoid{state}\nisotropy {fmt(panel['isotropy'])}, "
                     f"condition number {fmt(panel['condition_number'])}, volume {fmt(panel['volume'])}")
        ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(0.0, -0.02), fontsize=8.5)
    rows = "$J_\\omega$ (rows 1-3)" + " and $J_v$ (rows 4-6)"
    fig.suptitle(d["title"] + "\n" + f"image of $\\|\\dot q\\|$ = 1 rad/s through {rows} of the "
                 f"{d['form']} Jacobian, in frame {{{frame}}}", fontsize=12)
    fig.subplots_adjust(left=0.02, right=0.97, top=0.86, bottom=0.16, wspace=0.12)
    save(fig, prefix)


def _arr(rows):
    import numpy as np  # matplotlib depends on numpy: it is always there with it
    return np.array(rows)


# ---- reach: the arm at each iteration, goal and walls ------------------------------------------------

def wall_patch(ax, wall, centre, size):
    """A square of the plane n . p = d around the point of the plane nearest to centre."""
    n = wall["normal"]
    c = add(centre, n, wall["offset"] - sum(n[i] * centre[i] for i in range(3)))
    helper = [1, 0, 0] if abs(n[0]) < 0.9 else [0, 1, 0]
    u = [n[1] * helper[2] - n[2] * helper[1], n[2] * helper[0] - n[0] * helper[2], n[0] * helper[1] - n[1] * helper[0]]
    un = norm(u)
    u = [x / un for x in u]
    v = [n[1] * u[2] - n[2] * u[1], n[2] * u[0] - n[0] * u[2], n[0] * u[1] - n[1] * u[0]]
    h = size / 2
    corners = [add(add(c, u, sa * h), v, sb * h) for sa, sb in ((-1, -1), (1, -1), (1, 1), (-1, 1))]
    ax.add_collection3d(Poly3DCollection([corners], facecolor="orange", alpha=0.22, edgecolor="darkorange"))
    ax.quiver(c[0], c[1], c[2], n[0], n[1], n[2], length=0.1, color="darkorange", linewidth=2,
              arrow_length_ratio=0.3)
    return corners


def pick_iterations(count, max_drawn):
    if count <= max_drawn:
        return list(range(count))
    picks = {0, count - 1}
    for k in range(1, max_drawn - 1):
        picks.add(round(k * (count - 1) / (max_drawn - 1)))
    return sorted(picks)


def plot_reach(d, prefix):
    its = d["iterations"]
    fig = plt.figure(figsize=(12, 8.5))
    ax = fig.add_axes([0.0, 0.0, 0.72, 0.92], projection="3d")
    cmap = plt.get_cmap("viridis")
    drawn = pick_iterations(len(its), d["max_drawn"])
    pts = []
    handles = []
    for rank, k in enumerate(drawn):
        it = its[k]
        last = k == len(its) - 1
        frac = rank / max(1, len(drawn) - 1)
        colour = "black" if last else cmap(0.85 * frac)
        alpha = 1.0 if last else 0.25 + 0.55 * frac
        draw_links(ax, it["arm"], colour=colour, width=4.5 if last else 2.5, alpha=alpha)
        pts += arm_points(it["arm"])
        dist = it["distance_to_goal"]
        handles.append(Line2D([], [], color=colour, alpha=alpha, linewidth=3,
                              label=f"iteration {it['iteration']}" + ("" if dist is None else f": {dist * 1000:.1f} mm to goal")))
    last = its[-1]["arm"]
    draw_triad(ax, last["tool"]["origin"], last["tool"]["R"], 0.08, 2.5)
    tips = [it["arm"]["tool"]["origin"] for it in its]
    ax.plot([p[0] for p in tips], [p[1] for p in tips], [p[2] for p in tips], "--", color="tab:red",
            linewidth=1.2, marker=".", markersize=7)
    handles.append(Line2D([], [], color="tab:red", linestyle="--", marker=".", label="tool tip path"))
    a = its[-1]["axis"]
    t = tips[-1]
    ax.quiver(t[0], t[1], t[2], a[0], a[1], a[2], length=0.12, color="tab:blue", linewidth=2.5,
              arrow_length_ratio=0.25)
    handles.append(Line2D([], [], color="tab:blue", linewidth=2.5,
                          label=f"final tool axis [{a[0]:+.3f}, {a[1]:+.3f}, {a[2]:+.3f}]"))
    if d["goal"] is not None:
        g = d["goal"]
        ax.scatter([g[0]], [g[1]], [g[2]], marker="*", s=320, color="gold", edgecolor="black",
                   depthshade=False, zorder=10)
        handles.append(Line2D([], [], marker="*", markersize=15, color="gold", markeredgecolor="black",
                              linestyle="", label=f"goal ({g[0]:.2f}, {g[1]:.2f}, {g[2]:.2f}) m"))
        pts.append(g)
    centre = d["goal"] if d["goal"] is not None else tips[-1]
    for wall in d["walls"]:
        pts += wall_patch(ax, wall, centre, 0.5)
        handles.append(Line2D([], [], color="orange", linewidth=8, alpha=0.4,
                              label=f"wall {plane_text(wall)}\n(arrow points to the allowed side)"))
    pts.append([0, 0, 0])
    set_equal_3d(ax, pts)
    label_axes(ax, "s")
    ax.view_init(elev=18, azim=-60)
    fig.legend(handles=handles, loc="upper left", bbox_to_anchor=(0.70, 0.88))
    fig.text(0.71, 0.12, "Arms are drawn as links between the joint origins\n"
             "(earlier iterations faded), base at (0, 0, 0);\n"
             "the triad at the final tool tip is the tool frame\n"
             "(x red, y green, z blue).", fontsize=9, va="bottom")
    fig.suptitle(d["title"], fontsize=12)
    save(fig, prefix)


# ---- compare: the four controllers per iteration ------------------------------------------------------

def plot_compare(d, prefix):
    fig, axes = plt.subplots(3, 1, figsize=(10, 9.5), sharex=True)
    styles = {"ik": ("tab:blue", "o", "-"), "angle": ("tab:orange", "s", "--"), "wall": ("tab:green", "^", "-"),
              "angle_wall": ("tab:red", "D", ":")}
    for s in d["series"]:
        colour, marker, line = styles.get(s["controller"], ("black", "x", "-"))
        it = s["iteration"]
        kw = dict(color=colour, marker=marker, markersize=6, linewidth=1.8, linestyle=line,
                  label=f"{s['controller']} ({it[-1]} iterations)")
        axes[0].plot(it, [None if x is None else x * 1000 for x in s["distance_to_goal"]], **kw)
        axes[1].plot(it, s["axis_angle_deg"], **kw)
        axes[2].plot(it, [None if x is None else x * 1000 for x in s["wall_distance"]], **kw)
    axes[0].set_yscale("log")
    axes[0].axhline(3.0, color="gray", linestyle=":", linewidth=1.2)
    axes[0].text(0.01, 3.0, "3 mm tolerance", transform=axes[0].get_yaxis_transform(), ha="left",
                 va="bottom", color="gray")
    axes[0].set_ylabel("distance to goal (mm, log)")
    axes[1].set_ylabel("tool-axis change (deg)\nangle from the start axis")
    axes[2].set_ylabel("distance to the wall (mm)")
    axes[2].axhline(0.0, color="darkorange", linewidth=1.5)
    axes[2].text(0.99, 0.0, "wall", transform=axes[2].get_yaxis_transform(), ha="right", va="bottom",
                 color="darkorange")
    axes[2].set_xlabel("iteration (0 = start)")
    from matplotlib.ticker import MaxNLocator
    for ax in axes:
        ax.grid(True, alpha=0.3)
        ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    axes[0].legend(loc="upper right")
    w = d["walls"][0] if d["walls"] else None
    g = d["goal"]
    sub = f"goal ({g[0]:.2f}, {g[1]:.2f}, {g[2]:.2f}) m" if g else ""
    if w:
        sub += f"; wall {plane_text(w)} (only wall and angle_wall enforce it; + = allowed side)"
    fig.suptitle(d["title"] + "\n" + sub, fontsize=12)
    fig.tight_layout()
    save(fig, prefix)


# ---- traj: a motion's velocity, acceleration and jerk against the limits ------------------------------

def plot_traj(d, prefix):
    fig, axes = plt.subplots(3, 1, figsize=(12, 9.5), sharex=True)
    t = d["t"]
    cmap = plt.get_cmap("tab10")
    rows = (("velocity", "velocity / v_max", "v_max"), ("acceleration", "acceleration / a_max", "a_max"),
            ("jerk", "jerk / j_max", "j_max"))
    lines = []
    for ax, (key, label, limit) in zip(axes, rows):
        for k, j in enumerate(d["joints"]):
            line, = ax.plot(t, j[key], color=cmap(k % 10), linewidth=1.4)
            if key == "velocity":
                lines.append(line)
        for y in (-1.0, 1.0):
            ax.axhline(y, color="black", linestyle="--", linewidth=1.0)
        ax.set_ylabel(label)
        ax.set_ylim(-1.15, 1.15)
        ax.grid(True, alpha=0.3)
    axes[0].text(0.995, 1.0, "limit", transform=axes[0].get_yaxis_transform(), ha="right", va="bottom")
    axes[2].set_xlabel("t (s)")
    # One legend for the three panels, beside them (inside, it hid the motion): each joint with
    # its three limits, the units of the panels' ratios.
    labels = [f"{j['name']}\nv_max {fmt(j['v_max'], 5)} rad/s\na_max {fmt(j['a_max'], 5)} rad/s²"
              f"\nj_max {fmt(j['j_max'], 5)} rad/s³" for j in d["joints"]]
    fig.legend(lines, labels, loc="center right", fontsize=8, labelspacing=1.1, frameon=False)
    peak = d["peak"]
    fig.suptitle(d["title"] + "\nbackward differences of the commanded positions, as the arm computes them; "
                 f"peaks {fmt(peak[0])}, {fmt(peak[1])}, {fmt(peak[2])} of the limits", fontsize=11)
    fig.tight_layout(rect=(0, 0, 0.84, 1))
    save(fig, prefix)


def plot_path(d, prefix):
    """The tool path of a helixd log in 3D, measured against commanded, and the measured tool's
    distance from the commanded path over time."""
    fig = plt.figure(figsize=(11, 10.5))
    grid = fig.add_gridspec(2, 1, height_ratios=(1.6, 1.0), hspace=0.25)
    ax = fig.add_subplot(grid[0], projection="3d")
    ax.computed_zorder = False  # draw in the order given: the commanded path stays visible on top
    cmd = _arr(d["commanded"]).T
    meas = _arr(d["measured"]).T
    # The measured path wide and light, the commanded one thin and dark over it: where they
    # coincide (within a fraction of a millimetre) both stay visible.
    ax.plot(meas[0], meas[1], meas[2], color="tab:blue", linewidth=4.0, alpha=0.45, label="measured tool path", zorder=1)
    ax.plot(cmd[0], cmd[1], cmd[2], color="black", linestyle="--", linewidth=1.0, label="commanded tool path", zorder=2)
    set_equal_3d(ax, [tuple(p) for p in d["commanded"]] + [tuple(p) for p in d["measured"]])
    label_axes(ax, "base")
    ax.xaxis.labelpad = 10
    ax.yaxis.labelpad = 10
    ax.legend(loc="upper left", fontsize=8)
    dev = fig.add_subplot(grid[1])
    dev.plot(d["t"], [1e3 * x for x in d["deviation_m"]], color="tab:red", linewidth=1.2)
    dev.set_xlabel("t (s)")
    dev.set_ylabel("distance from the commanded path (mm)")
    dev.grid(True, alpha=0.3)
    fig.suptitle(d["title"] + f"\nlargest distance {fmt(1e3 * d['max_deviation_m'])} mm", fontsize=11)
    fig.subplots_adjust(left=0.08, right=0.97, top=0.93, bottom=0.06)
    save(fig, prefix)


def main():
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    kind, data, prefix = sys.argv[1:]
    with open(data) as f:
        d = json.load(f)
    {"robot": plot_robot, "ellipsoid": plot_ellipsoid, "reach": plot_reach, "compare": plot_compare,
     "traj": plot_traj, "path": plot_path}[kind](d, prefix)


if __name__ == "__main__":
    main()
