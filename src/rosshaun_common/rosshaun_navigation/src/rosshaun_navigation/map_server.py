"""Core of the map_server and map_saver nodes (no ROS import): command lines and map files.

map_server usage, as ROS's::

    map_server MAP.yaml           # publishes map, map_metadata; serves static_map; ~frame_id

map_saver usage, as ROS's::

    map_saver [--occ 65] [--free 25] [-f NAME] [map:=/some/map/topic]

map_saver writes ``NAME.pgm`` then ``NAME.yaml``, each atomically, so a crash never leaves a
half-written map or a YAML pointing at a missing image.
"""
import argparse
import os
from dataclasses import dataclass

from .occupancy import MapError, OccupancyMap, load_map, save_map


@dataclass(frozen=True)
class SaverOptions:
    basename: str = "map"
    threshold_occupied: int = 65  # cells >= this are written black (occupied)
    threshold_free: int = 25      # known cells <= this are written white (free)


class UsageError(ValueError):
    """A bad command line; the message says what is wrong."""


class _Parser(argparse.ArgumentParser):
    def error(self, message):
        raise UsageError(f"{self.prog}: {message}\n{self.format_usage()}")


def parse_saver_args(argv) -> SaverOptions:
    """map_saver's options from ``argv`` (without the program name, ROS remappings removed)."""
    parser = _Parser(prog="map_saver", description="Save the map published on 'map' as NAME.pgm + NAME.yaml.")
    parser.add_argument("-f", dest="basename", default="map", help="map file name without extension")
    parser.add_argument("--occ", dest="threshold_occupied", type=int, default=65,
                        help="cells with occupancy >= this (0..100) are occupied")
    parser.add_argument("--free", dest="threshold_free", type=int, default=25,
                        help="known cells with occupancy <= this (0..100) are free")
    args = parser.parse_args(list(argv))
    if not 0 <= args.threshold_free < args.threshold_occupied <= 100:
        raise UsageError("map_saver: need 0 <= --free < --occ <= 100")
    if not args.basename or args.basename.endswith(os.sep):
        raise UsageError("map_saver: -f needs a file name")
    return SaverOptions(args.basename, args.threshold_occupied, args.threshold_free)


def save_occupancy(grid: OccupancyMap, options: SaverOptions) -> str:
    """Write the map as map_saver does (trinary image; the YAML's thresholds are map_saver's
    0.65 / 0.196). Returns the YAML path; MapError names the file on failure."""
    directory = os.path.dirname(os.path.abspath(options.basename))
    if not os.path.isdir(directory):
        raise MapError(f"{options.basename}.yaml: directory {directory} does not exist")
    try:
        return save_map(options.basename, grid, "trinary", 0.65, 0.196,
                        threshold_occupied=options.threshold_occupied, threshold_free=options.threshold_free)
    except OSError as e:
        raise MapError(f"{options.basename}.yaml: cannot write map: {e}") from e


def parse_server_args(argv) -> str:
    """The YAML path from map_server's command line (without the program name)."""
    parser = _Parser(prog="map_server", description="Publish a map_server map (YAML + image).")
    parser.add_argument("map", help="map YAML file")
    return parser.parse_args(list(argv)).map


def load_for_server(yaml_path, frame_id="map") -> OccupancyMap:
    """Load the map to serve; MapError names the file and field on any problem."""
    return load_map(yaml_path, frame_id)
