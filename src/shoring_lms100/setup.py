# Used by catkin_python_setup() in CMakeLists.txt; do not call it directly.
from catkin_pkg.python_setup import generate_distutils_setup
from setuptools import setup

setup_args = generate_distutils_setup(
    packages=["shoring_lms100"],
    package_dir={"": "src"},
)

setup(**setup_args)
