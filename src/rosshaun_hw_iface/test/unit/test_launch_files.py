"""The package's launch files parse and name nodes that exist (as husky's roslaunch_add_file_check)."""
import glob
import os

import pytest
from roslaunch.rlutil import check_roslaunch

LAUNCH_DIR = os.path.join(os.path.dirname(__file__), "..", "..", "launch")


@pytest.mark.parametrize("path", sorted(glob.glob(os.path.join(LAUNCH_DIR, "*.launch"))), ids=os.path.basename)
def test_launch_file_checks(path):
    assert check_roslaunch(path) is None
