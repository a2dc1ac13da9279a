# Installs the package's Python module (src/three_sd_lidar) through catkin; do not run directly.
from setuptools import setup

from catkin_pkg.python_setup import generate_distutils_setup

setup(**generate_distutils_setup(packages=["three_sd_lidar"], package_dir={"": "src"}))
