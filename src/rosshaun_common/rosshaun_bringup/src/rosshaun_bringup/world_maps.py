"""The maps a perfect mapping drive would save for a simulator world, for tests that start in
mowing mode: the occupancy the 3sd scanner can see (obstacles above its scan plane) as
``<basename>.yaml/.pgm`` and the world's lawns and no-go areas as ``<basename>_perimeter.yaml``,
both in the world's (map) frame."""
import os

from automow_maps.zones import Perimeter, save_perimeter
from rosshaun_description.dimensions import load_dimensions
from rosshaun_sim.truth import save_true_map


def save_world_maps(world, basename: str) -> str:
    """Writes both files (atomically, folder created); returns the map YAML path."""
    os.makedirs(os.path.dirname(os.path.abspath(basename)), exist_ok=True)
    scan_height = load_dimensions().turret.height_above_ground  # what amcl can match against
    path = save_true_map(world, basename, min_height=scan_height)
    save_perimeter(basename + "_perimeter.yaml",
                   Perimeter(lawns=[lawn.polygon.tolist() for lawn in world.lawns],
                             no_go=[area.polygon.tolist() for area in world.no_go]))
    return path
