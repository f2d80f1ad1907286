# The package's Python modules (python/), for catkin_python_setup(): in devel space they are
# found through the workspace's setup files, in install space they are installed beside the
# message modules. Not meant for pip.
from catkin_pkg.python_setup import generate_distutils_setup
from setuptools import setup

setup(**generate_distutils_setup(packages=["wifi_scanner", "wmm_lcm", "wmm_maps"],
                                 package_dir={"": "python"}))
