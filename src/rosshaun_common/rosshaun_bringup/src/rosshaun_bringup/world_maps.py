"""The maps a perfect mapping drive would save for a simulator world, for tests that start in
mowing mode: the occupancy the 3sd scanner can see (obstacles above its scan plane) as
``<basename>.yaml/.pgm`` and, as ``<basename>_perimeter.yaml``, the corners the operator
records: the track ``inset`` m inside each lawn (what ``mapping_drive`` drives, thesis 4.5) and
the world's no-go areas. Both are in the world's (map) frame."""
import os

from automow_maps.zones import Perimeter, save_perimeter
from rosshaun_description.dimensions import load_dimensions
from rosshaun_sim.truth import save_true_map

from .operator import DEFAULT_INSET, inset_track


def world_perimeter(world, inset: float = DEFAULT_INSET) -> Perimeter:
    """The perimeter a perfect mapping drive records in `world`."""
    return Perimeter(lawns=[inset_track(lawn.polygon.tolist(), inset) for lawn in world.lawns],
                     no_go=[area.polygon.tolist() for area in world.no_go])


def save_world_maps(world, basename: str, inset: float = DEFAULT_INSET) -> str:
    """Writes both files (atomically, folder created); returns the map YAML path."""
    os.makedirs(os.path.dirname(os.path.abspath(basename)), exist_ok=True)
    scan_height = load_dimensions().turret.height_above_ground  # what amcl can match against
    path = save_true_map(world, basename, min_height=scan_height)
    save_perimeter(basename + "_perimeter.yaml", world_perimeter(world, inset))
    return path
