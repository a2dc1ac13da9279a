# Installs the package's Python module (src/rosshaun_hw_iface) through catkin; do not run directly.
from setuptools import setup

from catkin_pkg.python_setup import generate_distutils_setup

setup(**generate_distutils_setup(packages=["rosshaun_hw_iface", "rosshaun_hw_iface.rosserial"], package_dir={"": "src"}))
