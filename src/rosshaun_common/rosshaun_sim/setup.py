# Installs the package's Python module (src/rosshaun_sim) through catkin; do not run directly.
from setuptools import setup

from catkin_pkg.python_setup import generate_distutils_setup

setup(**generate_distutils_setup(packages=["rosshaun_sim", "rosshaun_sim.devices"], package_dir={"": "src"},
                                 package_data={"rosshaun_sim": ["worlds/*.yaml"]}))
