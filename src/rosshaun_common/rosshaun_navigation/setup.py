# Installs the package's Python module (src/rosshaun_navigation and its subpackages: amcl, slam,
# move_base) through catkin; do not run directly.
from setuptools import find_packages, setup

from catkin_pkg.python_setup import generate_distutils_setup

setup(**generate_distutils_setup(packages=find_packages("src"), package_dir={"": "src"}))
