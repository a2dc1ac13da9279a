"""``field_mapper``'s core (no ROS): corners recorded one button press at a time.

The first polygon is the main lawn; ``start_polygon("no_go")`` or ``start_polygon("lawn")``
begins the next one (a flower bed, a pond, a second lawn zone). The robot cannot stand on a
bed or a pond: a no-go island is recorded by driving round it, and ``no_go_inset`` says how far
inside that loop the island's edge lies, so the saved outline is the loop shrunk by it::

    >>> rec = Recorder(min_corner_distance=0.1)
    >>> for x, y in [(0, 0), (5, 0), (5, 0.05), (5, 4), (0, 4)]:
    ...     _ = rec.add_corner(x, y)
    >>> [len(p.corners) for p in rec.polygons]
    [4]

A corner pressed while SLAM is still mapping is where the robot stood in the map as it was
then; SLAM keeps correcting the map after that (a loop closure, the best particle changing), and
the saved map is the corrected one. So each corner also remembers where it lay relative to the
newest pose of SLAM's trajectory (``Anchor``: that pose's stamp and the corner in its frame), and
``reanchor`` puts it back beside the same pose of the final, corrected trajectory before saving
(and, given a ``refine`` function and the scan SLAM took at that pose, beside where that scan
fits the saved map best: ``automow_maps.relocalize``)::

    >>> rec = Recorder()
    >>> _ = rec.add_corner(2.0, 1.0, anchor_to((1.0, 1.0, 0.0), 2.0, 1.0, stamp=10.0))
    >>> rec.reanchor({10.0: (1.0, 1.5, math.pi / 2)})  # that pose, finally: 0.5 m north, turned left
    [1.8027756377319946]
    >>> [(round(x, 6), round(y, 6)) for x, y in rec.polygons[0].corners]
    [(1.0, 2.5)]
"""
import bisect
import math
from dataclasses import dataclass, field
from typing import Callable, Dict, List, Optional, Tuple

from .geometry import ZoneError, clean_polygon, polygons_of, shrink
from .zones import Perimeter

KINDS = ("lawn", "no_go")


@dataclass(frozen=True)
class Anchor:
    """A corner relative to one pose of SLAM's trajectory: that pose's stamp [s] and the corner
    in its frame (x ahead, y left) [m]."""

    stamp: float
    x: float
    y: float
    points: object = field(default=None, compare=False, repr=False)  # that pose's scan endpoints (N, 2), base frame


def anchor_to(pose, x, y, stamp, points=None) -> Anchor:
    """The corner (x, y) in the frame of trajectory ``pose`` (x, y, yaw), stamped ``stamp``, with
    the endpoints of the scan taken at that pose (base frame) if known."""
    px, py, yaw = pose
    c, s = math.cos(yaw), math.sin(yaw)
    dx, dy = x - px, y - py
    return Anchor(float(stamp), c * dx + s * dy, -s * dx + c * dy, points)


def place(anchor: Anchor, pose) -> Tuple[float, float]:
    """The anchored corner beside trajectory ``pose`` (x, y, yaw)."""
    px, py, yaw = pose
    c, s = math.cos(yaw), math.sin(yaw)
    return px + c * anchor.x - s * anchor.y, py + s * anchor.x + c * anchor.y


@dataclass
class RecordedPolygon:
    kind: str
    corners: List[Tuple[float, float]] = field(default_factory=list)
    anchors: List[Optional[Anchor]] = field(default_factory=list)   # one per corner (None: none)


class Recorder:
    def __init__(self, min_corner_distance=0.1, frame_id="map", no_go_inset=0.0):
        if no_go_inset < 0.0:
            raise ValueError(f"no_go_inset: must be >= 0 m, got {no_go_inset}")
        self.min_corner_distance = float(min_corner_distance)
        self.no_go_inset = float(no_go_inset)
        self.frame_id = frame_id
        self.polygons = [RecordedPolygon("lawn")]

    @property
    def current(self) -> RecordedPolygon:
        return self.polygons[-1]

    def add_corner(self, x, y, anchor: Optional[Anchor] = None) -> bool:
        """Store (x, y) as the current polygon's next corner, with its ``anchor`` on SLAM's
        trajectory if known; False (ignored) if it is within ``min_corner_distance`` of the
        previous one (a double press)."""
        corners = self.current.corners
        if corners:
            px, py = corners[-1]
            if ((x - px) ** 2 + (y - py) ** 2) ** 0.5 < self.min_corner_distance:
                return False
        corners.append((float(x), float(y)))
        self.current.anchors.append(anchor)
        return True

    def reanchor(self, trajectory: Dict[float, Tuple[float, float, float]], tolerance: float = 1e-3,
                 refine: Optional[Callable] = None) -> List[float]:
        """Move every anchored corner beside its pose in ``trajectory`` (stamp -> (x, y, yaw), the
        final corrected one); corners without an anchor, or whose pose is not in it (within
        ``tolerance`` s), stay. With ``refine(pose, points) -> pose``, an anchor's pose is first
        refined with its scan's endpoints. Returns how far each moved corner moved [m]."""
        stamps = sorted(trajectory)
        moved = []
        for poly in self.polygons:
            for i, anchor in enumerate(poly.anchors):
                if anchor is None or not stamps:
                    continue
                k = bisect.bisect_left(stamps, anchor.stamp)
                near = min((stamps[j] for j in (k - 1, k) if 0 <= j < len(stamps)), key=lambda t: abs(t - anchor.stamp))
                if abs(near - anchor.stamp) > tolerance:
                    continue
                pose = trajectory[near]
                if refine is not None and anchor.points is not None:
                    pose = refine(pose, anchor.points)
                x, y = place(anchor, pose)
                moved.append(math.hypot(x - poly.corners[i][0], y - poly.corners[i][1]))
                poly.corners[i] = (float(x), float(y))
        return moved

    def start_polygon(self, kind):
        if kind not in KINDS:
            raise ZoneError(f"polygon kind must be one of {', '.join(KINDS)}, got {kind!r}")
        if not self.current.corners:
            self.current.kind = kind  # nothing recorded yet: just change what it is
        else:
            self.polygons.append(RecordedPolygon(kind))

    def undo(self) -> bool:
        """Drop the last corner (of the current polygon); False if there is none."""
        if self.current.corners:
            self.current.corners.pop()
            self.current.anchors.pop()
            return True
        if len(self.polygons) > 1:
            self.polygons.pop()
            return self.undo()
        return False

    def to_perimeter(self) -> Perimeter:
        """The recording as a Perimeter; empty polygons are left out, any other polygon that is
        not usable (fewer than 3 corners, no area, a no-go loop with nothing left
        ``no_go_inset`` inside it) raises ZoneError naming it."""
        lawns, no_go = [], []
        for poly in self.polygons:
            if not poly.corners:
                continue
            target = lawns if poly.kind == "lawn" else no_go
            name = f"{'lawns' if poly.kind == 'lawn' else 'no_go'}[{len(target)}]"
            target.extend(self.saved_outlines(poly, name))
        if not lawns:
            raise ZoneError("no lawn recorded: press save_pose at three or more corners first")
        return Perimeter(lawns=lawns, no_go=no_go, frame_id=self.frame_id)

    def saved_outlines(self, poly: RecordedPolygon, name="polygon"):
        """What ``to_perimeter`` saves for ``poly``: its corners, or for a no-go loop with a
        ``no_go_inset`` the island's outline(s) inside it. ZoneError if it is not usable."""
        cleaned = clean_polygon(poly.corners, name, warn=lambda _msg: None)
        if poly.kind == "no_go" and self.no_go_inset > 0.0:
            return self._island_outlines(cleaned, name)
        return [list(poly.corners)]

    def _island_outlines(self, loop, name):
        """The island's outline(s) ``no_go_inset`` inside the driven ``loop`` (a loop pinched in
        the middle leaves two islands); an island's holes are filled (it stays all no-go)."""
        parts = polygons_of(shrink(loop, self.no_go_inset))
        if not parts:
            raise ZoneError(f"{name}: nothing left {self.no_go_inset:.2f} m inside the recorded loop "
                            f"(loop too small for no_go_inset)")
        return [[(float(x), float(y)) for x, y in part.exterior.coords[:-1]] for part in parts]
