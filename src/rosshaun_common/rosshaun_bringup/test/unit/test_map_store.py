import os

import numpy as np
import pytest

from rosshaun_bringup.map_store import MapStore, SaveRefused, map_basename
from rosshaun_navigation.occupancy import MapError, OccupancyMap, load_map


def grid(value):
    data = np.full((4, 6), -1, dtype=np.int8)
    data[1, 1:5] = value
    data[2, 2] = 0
    return OccupancyMap(data, 0.05, (-1.0, 2.0, 0.0))


def test_saves_the_newest_map_into_a_new_directory_and_overwrites(tmp_path):
    store = MapStore(str(tmp_path / "maps" / "garden"))
    store.update(grid(0))
    store.update(grid(100))
    path = store.save()
    assert path == str(tmp_path / "maps" / "garden.yaml")
    loaded = load_map(path)
    assert loaded.data[1, 1] == 100 and loaded.data[2, 2] == 0 and loaded.data[0, 0] == -1
    assert loaded.origin[:2] == pytest.approx((-1.0, 2.0))
    store.update(grid(0))
    store.save()
    assert load_map(path).data[1, 1] == 0


def test_refuses_outside_mapping_mode_and_before_a_map(tmp_path):
    store = MapStore(str(tmp_path / "garden"))
    with pytest.raises(SaveRefused, match="no map"):
        store.save()
    store.update(grid(100))
    store.mapping_mode = False
    with pytest.raises(SaveRefused, match="mapping mode"):
        store.save()
    assert not os.listdir(tmp_path)


def test_unwritable_directory_names_the_file(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("x")
    store = MapStore(str(blocker / "garden"))
    store.update(grid(100))
    with pytest.raises(MapError, match="garden.yaml"):
        store.save()


def test_map_basename_expands_home_and_drops_yaml():
    assert map_basename("~/m/garden.yaml") == os.path.expanduser("~/m/garden")
    assert map_basename("/a/b") == "/a/b"


def test_world_maps_are_what_the_scanner_sees_and_the_lawn(tmp_path):
    from automow_maps.zones import load_perimeter
    from rosshaun_bringup.world_maps import save_world_maps
    from rosshaun_sim.world import load_world

    world = load_world("garden_default")
    path = save_world_maps(world, str(tmp_path / "maps" / "garden"))
    grid = load_map(path)
    perimeter = load_perimeter(str(tmp_path / "maps" / "garden_perimeter.yaml"))
    # the lawn is recorded as the operator drives it: 1 m inside the real edge, every corner kept
    from shapely.geometry import Polygon
    recorded, lawn = Polygon(perimeter.lawns[0]), Polygon(world.lawns[0].polygon)
    assert len(perimeter.lawns[0]) == len(world.lawns[0].polygon)
    assert lawn.contains(recorded)
    assert abs(lawn.exterior.distance(recorded.exterior) - 1.0) < 1e-6
    assert abs(recorded.hausdorff_distance(lawn) - 2 ** 0.5) < 1e-6  # mitred corners
    assert len(perimeter.no_go) == len(world.no_go) == 2
    # the house wall is mapped, the 10 cm border stones of the flower bed (below the scan plane) are not
    stones = [o for o in world.obstacles if o.type == "border_stone"]
    assert stones and grid.occupied().any()
    for stone in stones:
        pts = stone.points
        col, row = grid.world_to_cell(pts[:, 0], pts[:, 1])
        assert not grid.occupied()[row, col].any()
