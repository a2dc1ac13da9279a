"""The demo report's pictures (matplotlib, no display needed), all in the world frame:

* ``draw_map_and_zones`` - the saved SLAM map with boundary, safety zone and cut area;
* ``draw_plan`` - the planned route (perimeter laps, lanes, transits) over the map;
* ``draw_driven_path`` - the true path, with amcl's estimate, over the map;
* ``draw_coverage`` - where the blade really cut (ground truth) over the cut area and the lawn.
Each writes a PNG atomically and returns its path.
"""
import io
import os

import matplotlib

matplotlib.use("Agg")  # headless: the demo runs without a display
import matplotlib.pyplot as plt  # noqa: E402  (after the backend is chosen)
import numpy as np  # noqa: E402

from rosshaun_navigation.occupancy import atomic_write  # noqa: E402

ZONE_STYLES = {"boundary": ("tab:blue", "-"), "safety": ("tab:orange", "--"), "cut_area": ("tab:green", "-")}


def _figure(title):
    fig, ax = plt.subplots(figsize=(7, 6), dpi=110)
    ax.set_title(title)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m] (world)")
    ax.set_ylabel("y [m] (world)")
    return fig, ax


def _save(fig, path):
    buffer = io.BytesIO()
    fig.tight_layout()
    fig.savefig(buffer, format="png")
    plt.close(fig)
    atomic_write(path, buffer.getvalue())
    return path


def _draw_grid(ax, grid, frame):
    """The occupancy map, moved into the world by `frame` (axis-aligned maps only rotate by
    the start yaw; the demo worlds start at yaw 0, so the image is shifted, not rotated)."""
    shade = np.full(grid.data.shape, 0.85)  # unknown: light grey
    shade[(grid.data >= 0) & (grid.data < 50)] = 1.0  # free: white
    shade[grid.data >= 50] = 0.1  # occupied: black
    ox, oy, _ = grid.origin
    x0, y0, _ = frame.pose_to_world((ox, oy, 0.0))
    extent = (x0, x0 + grid.width * grid.resolution, y0, y0 + grid.height * grid.resolution)
    ax.imshow(shade, origin="lower", extent=extent, cmap="gray", vmin=0.0, vmax=1.0, interpolation="nearest")


def _draw_polygon(ax, geometry, color, style, label, width=1.5):
    polygons = getattr(geometry, "geoms", [geometry])
    for i, polygon in enumerate(polygons):
        for j, ring in enumerate([polygon.exterior, *polygon.interiors]):
            x, y = ring.xy
            ax.plot(x, y, color=color, linestyle=style, linewidth=width,
                    label=label if i == 0 and j == 0 else None)


def draw_map_and_zones(path, grid, frame, zones_world, lawn_world=None):
    fig, ax = _figure("Map from the mapping drive, with the zones")
    _draw_grid(ax, grid, frame)
    if lawn_world is not None:
        _draw_polygon(ax, lawn_world, "tab:olive", ":", "true lawn edge", 1.0)
    for name, geometry in zones_world.items():
        color, style = ZONE_STYLES[name]
        _draw_polygon(ax, geometry, color, style, name.replace("_", " "))
    ax.legend(loc="upper right", fontsize=8)
    return _save(fig, path)


def draw_plan(path, grid, frame, cut_area_world, plan_world):
    fig, ax = _figure(f"Planned route ({len(plan_world)} poses)")
    _draw_grid(ax, grid, frame)
    _draw_polygon(ax, cut_area_world, "tab:green", "-", "cut area")
    if plan_world:
        xy = np.array([p[:2] for p in plan_world])
        ax.plot(xy[:, 0], xy[:, 1], color="tab:red", linewidth=0.8, label="plan")
        ax.plot(*xy[0], "o", color="tab:red", label="first waypoint")
    ax.legend(loc="upper right", fontsize=8)
    return _save(fig, path)


def draw_driven_path(path, grid, frame, cut_area_world, true_xy, estimated_xy):
    fig, ax = _figure("Driven path while mowing: truth and amcl")
    _draw_grid(ax, grid, frame)
    _draw_polygon(ax, cut_area_world, "tab:green", "-", "cut area")
    if len(true_xy):
        ax.plot(true_xy[:, 0], true_xy[:, 1], color="tab:blue", linewidth=0.8, label="true path")
    if len(estimated_xy):
        ax.plot(estimated_xy[:, 0], estimated_xy[:, 1], color="tab:orange", linewidth=0.6, linestyle="--",
                label="amcl estimate")
    ax.legend(loc="upper right", fontsize=8)
    return _save(fig, path)


def draw_coverage(path, coverage_grid, cut_area_world, lawn_world, fraction, judged=None):
    """Cut (green) and missed (red) cells of the cut area; with the ``judged`` cell mask, the
    cells outside it (no blade reaches them) yellow."""
    fig, ax = _figure(f"Ground-truth coverage of the cut area: {100.0 * fraction:.1f} %"
                      + (" of its cuttable part" if judged is not None else ""))
    grid = coverage_grid.grid
    shade = np.full(coverage_grid.cut.shape, np.nan)
    shade[coverage_grid.in_cut_area] = 0.0  # missed
    if judged is not None:
        shade[coverage_grid.in_cut_area & ~judged] = 0.5  # out of every blade's reach
    shade[coverage_grid.cut] = 1.0  # cut
    ox, oy, _ = grid.origin
    extent = (ox, ox + grid.width * grid.resolution, oy, oy + grid.height * grid.resolution)
    ax.imshow(shade, origin="lower", extent=extent, cmap="RdYlGn", vmin=0.0, vmax=1.0, interpolation="nearest")
    _draw_polygon(ax, cut_area_world, "black", "-", "cut area", 1.0)
    if lawn_world is not None:
        _draw_polygon(ax, lawn_world, "tab:olive", ":", "true lawn edge", 1.0)
    ax.legend(loc="upper right", fontsize=8)
    return _save(fig, path)


def picture_names():
    """Caption -> file name, in the report's order."""
    return {"Map and zones": "map_zones.png", "Planned route": "plan.png", "Driven path": "driven_path.png",
            "Coverage over ground truth": "coverage.png"}


def picture_path(out_dir, caption):
    return os.path.join(out_dir, picture_names()[caption])
