"""The occupancy half of "save maps" (L2): field_mapper writes the corners, this writes the map.

`MapStore` keeps the newest SLAM map and writes it as ``<basename>.pgm`` + ``<basename>.yaml``
(map_server format, atomically, through rosshaun_navigation's writer) when asked, only in
mapping mode and only once a map has arrived. Same-named maps are overwritten (thesis 4.5).
"""
import os
from dataclasses import dataclass
from typing import Optional

from rosshaun_navigation.map_server import SaverOptions, save_occupancy
from rosshaun_navigation.occupancy import MapError, OccupancyMap


class SaveRefused(RuntimeError):
    """A save request that cannot be served now; the message says why (nothing is lost)."""


def map_basename(value: str) -> str:
    """``field/map`` as a basename: ``~`` expanded, a trailing ``.yaml`` dropped."""
    value = os.path.expanduser(str(value))
    return value[: -len(".yaml")] if value.endswith(".yaml") else value


@dataclass
class MapStore:
    basename: str
    mapping_mode: bool = True
    grid: Optional[OccupancyMap] = None

    def update(self, grid: OccupancyMap):
        self.grid = grid

    def save(self) -> str:
        """Write the newest map; returns the YAML path. SaveRefused outside mapping mode or
        before the first map; MapError (naming the file) when writing fails."""
        if not self.mapping_mode:
            raise SaveRefused("maps are saved only in mapping mode")
        if self.grid is None:
            raise SaveRefused("no map received yet on 'map'")
        directory = os.path.dirname(os.path.abspath(self.basename))
        try:
            os.makedirs(directory, exist_ok=True)
        except OSError as e:
            raise MapError(f"{self.basename}.yaml: cannot create {directory}: {e}") from e
        return save_occupancy(self.grid, SaverOptions(basename=self.basename))
