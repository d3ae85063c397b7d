"""colcon's build of the ROS 2 package tbm_rig_ros (build type ament_python).

The Python package is the repository's tbm_rig_ros/ (the symlink beside this file); name, version,
dependencies, console scripts and package data are read from the repository's pyproject.toml, which
the pip install (`pip install -e .` at the top, scripts/setup.sh) uses too. This file adds only the
ROS layout: every console script in lib/tbm_rig_ros (setup.cfg), each `tbm-rig-NAME` also as
NAME with '_' for '-' (`ros2 run tbm_rig_ros plc`, `bearing_sim`, ...), the ament index marker and
package.xml in share/.
"""

from __future__ import annotations

from pathlib import Path

from setuptools import find_packages, setup

try:
    import tomllib
except ModuleNotFoundError:  # Python 3.10
    try:
        import tomli as tomllib
    except ModuleNotFoundError:
        from setuptools.extern import tomli as tomllib

PACKAGE = "tbm_rig_ros"
# resolve(): colcon's --symlink-install runs a symlink to this file in the build directory
PYPROJECT = Path(__file__).resolve().parents[2] / "pyproject.toml"
NODE_PREFIX = "tbm-rig-"


def ros_executables(scripts: dict[str, str]) -> dict[str, str]:
    """The console scripts under their own names and each `tbm-rig-NAME` also as NAME, '-' → '_'."""
    names = dict(scripts)
    for script, target in scripts.items():
        if script.startswith(NODE_PREFIX):
            names.setdefault(script[len(NODE_PREFIX):].replace("-", "_"), target)
    return names


with PYPROJECT.open("rb") as f:
    pyproject = tomllib.load(f)
project = pyproject["project"]
setuptools_config = pyproject.get("tool", {}).get("setuptools", {})
find = setuptools_config.get("packages", {}).get("find", {})

setup(
    name=PACKAGE,
    version=project["version"],
    description=project.get("description", ""),
    license=project.get("license", {}).get("text"),
    python_requires=project.get("requires-python"),
    packages=find_packages(include=find.get("include", [f"{PACKAGE}*"])),
    package_data=setuptools_config.get("package-data", {}),
    install_requires=project.get("dependencies", []),
    extras_require=project.get("optional-dependencies", {}),
    entry_points={"console_scripts": [f"{name} = {target}" for name, target
                                      in ros_executables(project.get("scripts", {})).items()]},
    data_files=[
        ("share/ament_index/resource_index/packages", [f"resource/{PACKAGE}"]),
        (f"share/{PACKAGE}", ["package.xml"]),
    ],
    zip_safe=False,
)
