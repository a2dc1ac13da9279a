"""The lawn's perimeter file and the three zones computed from it (no ROS).

A *perimeter* is what ``field_mapper`` records: one or more lawn polygons (the corners the robot
stood on, about 1 m inside the real lawn edge) and no-go islands (flower beds, a pond). From it
``field_publisher`` computes, with true polygon buffers:

* **boundary** - the union of the lawns minus the no-go areas: the recorded outline itself;
* **safety zone** - the boundary shrunk by ``safety_offset`` and with every no-go area grown by
  ``safety_offset + no_go_margin``: where the robot's reference point (base_link) may go;
* **cut area** - the boundary shrunk by ``cut_offset``, no-go areas grown by
  ``cut_offset + no_go_margin``: where the blade disc may spin (the whole disc, not only its
  centre).

The recorded outline already lies about 1 m inside the real lawn edge (the thesis drives it that
way), a no-go outline is the bed or pond itself (field_mapper's ``no_go_inset`` turns the loop
driven round it into that outline): ``no_go_margin`` keeps the robot's body, which reaches
~0.47 m from base_link when it turns, off its edge (and its border stones).

The perimeter YAML (written by field_mapper, read by field_publisher)::

    frame_id: map
    lawns:                      # the first is the main lawn; further ones are extra lawn zones
      - [[0.0, 0.0], [10.0, 0.0], [10.0, 8.0], [0.0, 8.0]]
    no_go:                      # islands inside a lawn the mower must never enter
      - [[4.0, 3.0], [5.0, 3.0], [5.0, 4.0]]
"""
import os
from dataclasses import dataclass, field
from typing import List, Tuple

import yaml
from rosshaun_navigation.occupancy import atomic_write

from .geometry import ZoneError, clean_polygon, grow, shrink, union

Point = Tuple[float, float]


# The zone parameters live in one shared namespace, so field_publisher, path_planner,
# cutter_control and cutting_coverage compute the very same zones.
PARAM_NS = "field/"
DEFAULT_MAP = "~/.ros/rosshaun/garden"


@dataclass(frozen=True)
class ZoneParams:
    """The zone offsets, parameters ``field/safety_offset`` and ``field/cut_offset``.
    ``from_params(get)`` reads and validates them."""

    safety_offset: float = 0.30   # field/safety_offset [m]: boundary to safety zone (robot centre)
    cut_offset: float = 0.27      # field/cut_offset [m]: boundary to cut area (whole blade disc)
    no_go_margin: float = 0.25    # field/no_go_margin [m]: added to both around no-go areas

    @classmethod
    def from_params(cls, get, prefix=PARAM_NS):
        values = {}
        for name, default in (("safety_offset", cls.safety_offset), ("cut_offset", cls.cut_offset),
                              ("no_go_margin", cls.no_go_margin)):
            name = prefix + name
            value = get(name, default)
            try:
                value = float(value)
            except (TypeError, ValueError) as e:
                raise ValueError(f"{name}: expected a number in metres, got {value!r}") from e
            if not 0.0 <= value < 50.0:
                raise ValueError(f"{name}: must be in [0, 50) m, got {value}")
            values[name[len(prefix):]] = value
        return cls(**values)


@dataclass
class Perimeter:
    """Recorded polygons in ``frame_id``: lawns (first = main lawn) and no-go islands."""

    lawns: List[List[Point]] = field(default_factory=list)
    no_go: List[List[Point]] = field(default_factory=list)
    frame_id: str = "map"

    def to_dict(self):
        return {
            "frame_id": self.frame_id,
            "lawns": [[[float(x), float(y)] for x, y in poly] for poly in self.lawns],
            "no_go": [[[float(x), float(y)] for x, y in poly] for poly in self.no_go],
        }


@dataclass(frozen=True)
class Zones:
    boundary: object   # shapely Polygon / MultiPolygon
    safety: object
    cut_area: object
    no_go: object      # the union of the cleaned no-go polygons (possibly empty)


def _points(value, where):
    if not isinstance(value, list):
        raise ZoneError(f"{where}: expected a list of [x, y] corners")
    pts = []
    for i, p in enumerate(value):
        if not isinstance(p, (list, tuple)) or len(p) != 2:
            raise ZoneError(f"{where}[{i}]: expected [x, y], got {p!r}")
        try:
            pts.append((float(p[0]), float(p[1])))
        except (TypeError, ValueError) as e:
            raise ZoneError(f"{where}[{i}]: expected numbers, got {p!r}") from e
    return pts


def parse_perimeter(data, source="<perimeter>") -> Perimeter:
    if not isinstance(data, dict):
        raise ZoneError(f"{source}: expected a mapping with 'lawns' and 'no_go'")
    lawns = data.get("lawns")
    if not isinstance(lawns, list) or not lawns:
        raise ZoneError(f"{source}: field 'lawns' must be a non-empty list of polygons")
    no_go = data.get("no_go") or []
    if not isinstance(no_go, list):
        raise ZoneError(f"{source}: field 'no_go' must be a list of polygons")
    return Perimeter(
        lawns=[_points(p, f"{source}: lawns[{i}]") for i, p in enumerate(lawns)],
        no_go=[_points(p, f"{source}: no_go[{i}]") for i, p in enumerate(no_go)],
        frame_id=str(data.get("frame_id", "map")),
    )


def load_perimeter(path) -> Perimeter:
    try:
        with open(path) as f:
            data = yaml.safe_load(f)
    except FileNotFoundError as e:
        raise ZoneError(f"{path}: perimeter file not found") from e
    except yaml.YAMLError as e:
        raise ZoneError(f"{path}: not valid YAML: {e}") from e
    return parse_perimeter(data, path)


def save_perimeter(path, perimeter: Perimeter):
    """Write ``perimeter`` to ``path`` atomically (temp file in the same folder, then rename)."""
    directory = os.path.dirname(os.path.abspath(path))
    os.makedirs(directory, exist_ok=True)
    text = yaml.safe_dump(perimeter.to_dict(), default_flow_style=None, sort_keys=False)
    atomic_write(path, text.encode())
    return path


def perimeter_path_for_map(map_yaml_or_basename):
    """The perimeter file that lives next to a map: ``garden.yaml`` -> ``garden_perimeter.yaml``."""
    base = map_yaml_or_basename
    if base.endswith(".yaml"):
        base = base[: -len(".yaml")]
    return base + "_perimeter.yaml"


def map_basename_from_params(get, prefix=PARAM_NS):
    """``field/map``: the map's basename (``garden`` for garden.yaml / garden.pgm), ``~`` expanded."""
    value = str(get(prefix + "map", DEFAULT_MAP))
    if value.endswith(".yaml"):
        value = value[: -len(".yaml")]
    return os.path.expanduser(value)


def perimeter_file_from_params(get, prefix=PARAM_NS):
    """``field/perimeter_file`` if set, else the perimeter file next to ``field/map``."""
    explicit = get(prefix + "perimeter_file", "")
    if explicit:
        return os.path.expanduser(str(explicit))
    return perimeter_path_for_map(map_basename_from_params(get, prefix))


def compute_zones(perimeter: Perimeter, params: ZoneParams = ZoneParams(), warn=None) -> Zones:
    """Boundary, safety zone and cut area of ``perimeter``; ZoneError if one comes out empty."""
    kwargs = {} if warn is None else {"warn": warn}
    lawns = union(clean_polygon(p, f"lawns[{i}]", **kwargs) for i, p in enumerate(perimeter.lawns))
    no_go = union(clean_polygon(p, f"no_go[{i}]", **kwargs) for i, p in enumerate(perimeter.no_go))
    boundary = lawns.difference(no_go) if not no_go.is_empty else lawns
    boundary = union([boundary])
    if boundary.is_empty:
        raise ZoneError("boundary: the no-go areas cover the whole lawn")
    zones = {}
    for name, offset in (("safety", params.safety_offset), ("cut_area", params.cut_offset)):
        inner = shrink(lawns, offset)
        if not no_go.is_empty:
            inner = union([inner.difference(grow(no_go, offset + params.no_go_margin))])
        if inner.is_empty:
            raise ZoneError(f"{name}: nothing left of the lawn {offset:.2f} m inside the boundary "
                            f"(lawn too small or offset too large)")
        zones[name] = inner
    return Zones(boundary=boundary, safety=zones["safety"], cut_area=zones["cut_area"], no_go=no_go)
