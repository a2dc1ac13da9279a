# Installs the package's Python module (src/automow_planning) through catkin; do not run directly.
from setuptools import setup

from catkin_pkg.python_setup import generate_distutils_setup

setup(**generate_distutils_setup(packages=["automow_planning"], package_dir={"": "src"}))
