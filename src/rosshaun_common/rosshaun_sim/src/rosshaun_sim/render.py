"""Rendering to PNG (matplotlib, no display needed): the world, the ground-truth path and
optional overlays - an occupancy map, an estimated path, planned lanes, the grass raster."""
import math
import os

import numpy as np

_OBSTACLE_COLOURS = {
    "wall": "#5b5b5b", "fence": "#8b5a2b", "hedge": "#2e6b2e", "tree": "#5c3b1e", "shrub": "#3f8f3f",
    "glass": "#4fb3d9", "mirror": "#b0c4de", "border_stone": "#a0a0a0", "furniture": "#a0522d",
}


def _xy(path):
    """(N, 2) from an (N, 2+) array or a list of (x, y, ...) or (t, x, y, yaw) tuples."""
    arr = np.asarray(path, dtype=float)
    if arr.ndim != 2 or arr.shape[0] == 0:
        return np.zeros((0, 2))
    return arr[:, 1:3] if arr.shape[1] == 4 else arr[:, :2]


def render(world, out_path, truth_path=None, estimated_path=None, occupancy=None, lanes=None, grass=None,
           robot_pose=None, dims=None, title=None, dpi=120):
    """Draw ``world`` and the overlays given into ``out_path`` (PNG, written atomically).

    truth_path / estimated_path: (N, 2) xy or (t, x, y, yaw) rows [m]; occupancy: a
    rosshaun_navigation OccupancyMap (drawn underneath); lanes: list of (n, 2) polylines;
    grass: a GrassRaster (cut cells shaded); robot_pose: Pose2D, drawn as the footprint if
    ``dims`` is given, else as an arrow.
    """
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib import patches
    from matplotlib.figure import Figure

    fig = Figure(figsize=(8, 8))
    ax = fig.add_subplot(1, 1, 1)
    ax.set_aspect("equal")
    if occupancy is not None:
        res = occupancy.resolution
        ox, oy = occupancy.origin[:2]
        shade = np.where(occupancy.data < 0, 0.5, 1.0 - occupancy.data / 100.0)
        ax.imshow(shade, origin="lower", cmap="gray", vmin=0, vmax=1, alpha=0.6, zorder=0,
                  extent=(ox, ox + occupancy.width * res, oy, oy + occupancy.height * res))
    for lawn in world.lawns:
        ax.add_patch(patches.Polygon(lawn.polygon, closed=True, facecolor="#b8e0a0", edgecolor="#4a8a2a", zorder=1))
    for area in world.no_go:
        colour = "#6fa8dc" if area.kind == "pond" else "#c9a27e"
        ax.add_patch(patches.Polygon(area.polygon, closed=True, facecolor=colour, edgecolor="none", zorder=2))
    if grass is not None and grass.cut.any():
        res = grass.resolution
        ox, oy = grass.origin
        ax.imshow(np.ma.masked_where(~grass.cut, grass.cut.astype(float)), origin="lower", cmap="Greens",
                  vmin=0, vmax=1.4, alpha=0.7, zorder=3,
                  extent=(ox, ox + grass.width * res, oy, oy + grass.height * res))
    for o in world.obstacles:
        colour = _OBSTACLE_COLOURS.get(o.type, "black")
        if o.is_circle:
            ax.add_patch(patches.Circle(o.center, o.radius, facecolor=colour, edgecolor="black", lw=0.5, zorder=4))
        elif o.solid:
            ax.add_patch(patches.Polygon(o.points, closed=True, facecolor=colour, edgecolor="black", lw=0.5, zorder=4))
        else:
            pts = np.vstack([o.points, o.points[:1]]) if o.closed else o.points
            ax.plot(pts[:, 0], pts[:, 1], color=colour, lw=1.5 if o.type == "border_stone" else 2.5, zorder=4)
    for lane in lanes or ():
        lane = np.asarray(lane, dtype=float)
        ax.plot(lane[:, 0], lane[:, 1], color="#e69f00", lw=0.8, ls="--", zorder=5)
    truth = _xy(truth_path) if truth_path is not None else np.zeros((0, 2))
    if len(truth):
        ax.plot(truth[:, 0], truth[:, 1], color="#d62728", lw=1.2, label="ground truth", zorder=6)
    est = _xy(estimated_path) if estimated_path is not None else np.zeros((0, 2))
    if len(est):
        ax.plot(est[:, 0], est[:, 1], color="#1f77b4", lw=1.0, label="estimate", zorder=6)
    if robot_pose is not None:
        x, y, yaw = robot_pose[:3]
        if dims is not None:
            ch = dims.chassis
            corner = np.array([ch.x - ch.length / 2, -ch.width / 2])
            c, s = math.cos(yaw), math.sin(yaw)
            cx, cy = x + c * corner[0] - s * corner[1], y + s * corner[0] + c * corner[1]
            ax.add_patch(patches.Rectangle((cx, cy), ch.length, ch.width, angle=math.degrees(yaw),
                                           facecolor="none", edgecolor="#d62728", lw=1.2, zorder=7))
        ax.arrow(x, y, 0.4 * math.cos(yaw), 0.4 * math.sin(yaw), width=0.04, color="#d62728", zorder=7)
    xmin, ymin, xmax, ymax = world.bounds(margin=0.5)
    ax.set_xlim(xmin, xmax)
    ax.set_ylim(ymin, ymax)
    ax.set_xlabel("x [m] (map)")
    ax.set_ylabel("y [m] (map)")
    ax.set_title(title or world.name)
    if len(truth) or len(est):
        ax.legend(loc="upper right", fontsize=8)
    tmp = f"{out_path}.{os.getpid()}.tmp.png"
    fig.savefig(tmp, dpi=dpi, bbox_inches="tight")
    os.replace(tmp, out_path)
    return out_path


def render_simulation(sim, out_path, **overlays):
    """Render a Simulation: its world, ground-truth path, grass raster and the robot, plus any
    overlays of :func:`render` (occupancy, estimated_path, lanes, title)."""
    overlays.setdefault("truth_path", sim.path)
    overlays.setdefault("grass", sim.grass)
    overlays.setdefault("robot_pose", sim.robot.pose)
    overlays.setdefault("dims", sim.dims)
    return render(sim.world, out_path, **overlays)
