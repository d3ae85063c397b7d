"""System test: the repository as the source of a ROS 2 colcon workspace.

The files a clean clone has (`git ls-files`, plus files not yet added and not ignored, read from
the working tree) are copied to `<tmp>/src/tbm-rig-ros` and built once for the module with
`colcon build` against the set-up's venv (colcon from PyPI, requirements-colcon.txt), as on a lab
machine with ROS 2 Jazzy. Then the install tree is checked for the layout `ros2 run` and `ros2 pkg`
use, and the nodes are started from it exactly as `ros2 run tbm_rig_ros NODE --ros-args ...` starts
them: the executable `install/tbm_rig_ros/lib/tbm_rig_ros/NODE`, in the environment of
`source install/setup.bash`."""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import pytest

from tbm_rig_ros import contract
from waiting import ChildProcess, wait_until

try:
    import tomllib
except ModuleNotFoundError:  # Python 3.10
    from setuptools.extern import tomli as tomllib

pytestmark = pytest.mark.system

ROOT = Path(__file__).resolve().parents[2]
VENV = Path(sys.prefix)
PACKAGE = "tbm_rig_ros"
MSGS = "tbm_rig_msgs"
PACKAGE_DIR = Path("ros") / PACKAGE            # the ament_python package, relative to the checkout
BUILD_TIMEOUT_S = 900
START_TIMEOUT_S = 120                          # several nodes importing numpy/scipy on 2 busy cores
PYPROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))
# Imports of the package that have no rosdep key of their own: they come with another key
# (mcap's compressors with mcap-ros2-support's mcap) or are installed with pip (README; SALib, the
# sensitivity study's sampling, has no key in rosdistro's python.yaml).
NO_ROSDEP_KEY = {"zlib_ng", "zstandard", "lz4", "foxglove", "SALib"}
# Python imports → the rosdep key package.xml must name (rosdistro's rosdep/python.yaml).
ROSDEP_KEYS = {"numpy": "python3-numpy", "scipy": "python3-scipy", "numba": "python3-numba",
               "yaml": "python3-yaml", "matplotlib": "python3-matplotlib", "mcap": "mcap-ros2-support",
               "mcap_ros2": "mcap-ros2-support", "rosbags": "python3-rosbags-pip",
               "rich": "python3-rich"}


def expected_executables() -> dict[str, str]:
    """Every console script of pyproject.toml, and each `tbm-rig-NAME` also as NAME ('-' → '_')."""
    scripts = PYPROJECT["project"]["scripts"]
    return {**scripts, **{s.removeprefix("tbm-rig-").replace("-", "_"): target for s, target in scripts.items()
                          if s.startswith("tbm-rig-")}}


def copy_checkout(dest: Path) -> None:
    """The files a clean clone would have, as they are in the working tree (symlinks as symlinks)."""
    listed = subprocess.run(["git", "ls-files", "-z", "--cached", "--others", "--exclude-standard"],
                            cwd=ROOT, capture_output=True, check=True, timeout=60).stdout
    for name in filter(None, listed.decode().split("\0")):
        source, target = ROOT / name, dest / name
        if not os.path.lexists(source):  # deleted in the working tree, not yet in the index
            continue
        target.parent.mkdir(parents=True, exist_ok=True)
        if source.is_symlink():
            target.symlink_to(os.readlink(source))
        else:
            shutil.copy2(source, target)


def tree(path: Path) -> set[str]:
    return {str(Path(d, f).relative_to(path)) for d, dirs, files in os.walk(path) for f in files + dirs}


def cmake_args(checkout: Path) -> list[str]:
    """The CMake arguments scripts/setup.sh builds tbm_rig_msgs with against the venv's ROS."""
    return ["-DBUILD_TESTING=OFF", f"-DPython3_EXECUTABLE={VENV / 'bin' / 'python'}",
            f"-DCMAKE_PROJECT_INCLUDE={checkout / 'msg_schemas' / 'cmake' / 'drop_missing_include_dirs.cmake'}"]


def underlay_env(ws: Path) -> dict[str, str]:
    """The venv as the ROS underlay (what `source /opt/ros/jazzy/setup.bash` gives a lab machine)."""
    env = {k: v for k, v in os.environ.items() if not k.startswith(("COLCON_", "AMENT_", "CMAKE_PREFIX"))}
    # The underlay's libraries in a fixed order, below the install's (setup.bash prepends those).
    # Left to itself, the PyPI wheels' start-up hook (ros_wheels_bootstrapper) would rebuild
    # LD_LIBRARY_PATH from a set, in no fixed order, and a node might load the C libraries of the
    # venv's own tbm_rig_msgs (scripts/setup.sh) instead of the install's.
    site = VENV / "lib" / f"python{sys.version_info.major}.{sys.version_info.minor}" / "site-packages"
    libs = [str(VENV / "lib"), *sorted(str(p) for p in site.glob("ros_*.libs"))]
    env.update(LD_LIBRARY_PATH=os.pathsep.join(libs), _ROS_WHEELS_BOOTSTRAP_COMPLETE="1")
    env.update(PATH=f"{VENV / 'bin'}{os.pathsep}{env.get('PATH', '')}", AMENT_PREFIX_PATH=str(VENV),
               CMAKE_PREFIX_PATH=str(VENV), COLCON_HOME=str(ws / ".colcon"),  # no user defaults
               # every core, whatever the load: colcon's default (-j N -l N) builds serially on a
               # machine whose load average is above its core count (the rest of the test suite)
               MAKEFLAGS=f"-j{os.cpu_count() or 1}")
    return env


@dataclass
class Workspace:
    root: Path
    checkout: Path
    tree_before: set[str]
    tree_after: set[str]
    build_s: float
    env: dict[str, str]             # after `source install/setup.bash`

    @property
    def install(self) -> Path:
        return self.root / "install"

    def executable(self, name: str) -> Path:
        return self.install / PACKAGE / "lib" / PACKAGE / name


@pytest.fixture(scope="module")
def workspace(tmp_path_factory) -> Workspace:
    colcon = VENV / "bin" / "colcon"
    assert colcon.exists(), f"{colcon} missing: scripts/setup.sh installs colcon (requirements-colcon.txt)"
    ws = tmp_path_factory.mktemp("colcon_ws")
    checkout = ws / "src" / "tbm-rig-ros"
    copy_checkout(checkout)
    before = tree(checkout)
    env = underlay_env(ws)
    started = time.monotonic()
    build = subprocess.run([str(colcon), "build", "--cmake-args", *cmake_args(checkout)],
                           cwd=ws, env=env, capture_output=True, text=True, timeout=BUILD_TIMEOUT_S, check=False)
    build_s = time.monotonic() - started
    logs = "".join(f"\n--- {log}\n" + log.read_text(errors="replace")[-3000:]
                   for log in sorted((ws / "log").glob("latest_build/*/stdout_stderr.log")))
    assert build.returncode == 0, build.stdout[-3000:] + build.stderr[-3000:] + logs
    print(f"colcon build of both packages: {build_s:.1f} s", file=sys.stderr)
    sourced = subprocess.run(["bash", "-c", '. install/setup.bash && env -0'], cwd=ws, env=env,
                             capture_output=True, check=True, timeout=60).stdout
    install_env = dict(item.split("=", 1) for item in sourced.decode().split("\0") if "=" in item)
    return Workspace(ws, checkout, before, tree(checkout), build_s, install_env)


@pytest.fixture(scope="module")
def installed(workspace) -> dict:
    """What the install's Python sees: the ament index (as `ros2 run` / `ros2 pkg` read it), the
    modules it imports and the distribution's metadata."""
    script = f"""
import json, os, importlib.metadata as md
from ament_index_python.packages import get_package_prefix, get_package_share_directory
import {PACKAGE}, {MSGS}.msg
prefix = get_package_prefix({PACKAGE!r})
lib = os.path.join(prefix, "lib", {PACKAGE!r})
dist = md.distribution({PACKAGE!r})
print(json.dumps({{
    "prefix": prefix, "share": get_package_share_directory({PACKAGE!r}),
    "msgs_prefix": get_package_prefix({MSGS!r}),
    # what `ros2 pkg executables` lists: the executable files under <prefix>/lib/<package>
    "executables": sorted(f for f in os.listdir(lib) if os.access(os.path.join(lib, f), os.X_OK)),
    "package_file": {PACKAGE}.__file__, "msgs_file": {MSGS}.msg.__file__,
    "entry_points": {{e.name: e.value for e in dist.entry_points if e.group == "console_scripts"}},
    "version": dist.version, "requires": dist.requires or [], "metadata_path": str(dist.locate_file("")),
}}))
"""
    result = subprocess.run([sys.executable, "-c", script], env=workspace.env, cwd=workspace.root,
                            capture_output=True, text=True, timeout=60, check=False)
    assert result.returncode == 0, result.stdout + result.stderr
    return json.loads(result.stdout)


def node_env(workspace: Workspace, ros_env: dict[str, str]) -> dict[str, str]:
    return dict(workspace.env, ROS_DOMAIN_ID=ros_env["ROS_DOMAIN_ID"],
                ROS_AUTOMATIC_DISCOVERY_RANGE=ros_env["ROS_AUTOMATIC_DISCOVERY_RANGE"])


def ros2_run(workspace: Workspace, env: dict[str, str], cwd: Path, node: str, *ros_args: str) -> ChildProcess:
    """`ros2 run tbm_rig_ros NODE --ros-args ROS_ARGS`: the package's executable, run directly."""
    return ChildProcess([str(workspace.executable(node)), "--ros-args", *ros_args], env=env, cwd=cwd)


def loaded_message_libraries(pid: int) -> set[str]:
    """The tbm_rig_msgs shared objects (C libraries and Python extensions) a process has mapped."""
    maps = Path(f"/proc/{pid}/maps").read_text(encoding="utf-8")
    return {line.split(None, 5)[5] for line in maps.splitlines()
            if len(line.split(None, 5)) == 6 and f"{MSGS}" in line.split(None, 5)[5]}


def test_the_build_writes_nothing_into_the_source_tree(workspace):
    assert workspace.tree_after == workspace.tree_before
    assert {p.name for p in workspace.root.iterdir()} <= {".colcon", "build", "install", "log", "src"}


def test_the_install_tree_has_the_layout_ros2_run_and_ros2_pkg_use(workspace, installed):
    share = workspace.install / PACKAGE / "share"
    for package in (PACKAGE, MSGS):
        assert (workspace.install / package / "share" / "ament_index" / "resource_index" / "packages"
                / package).is_file(), package
    assert (share / PACKAGE / "package.xml").read_bytes() == (workspace.checkout / PACKAGE_DIR
                                                              / "package.xml").read_bytes()
    assert Path(installed["prefix"]) == workspace.install / PACKAGE
    assert Path(installed["share"]) == share / PACKAGE
    assert Path(installed["msgs_prefix"]) == workspace.install / MSGS
    assert set(installed["executables"]) == set(expected_executables())
    assert installed["entry_points"] == expected_executables()
    assert {"plc", "bearing_sim", "dh5980", "thermo", "recorder", "player"} <= set(installed["executables"])
    for name in installed["executables"]:
        first = workspace.executable(name).read_text(encoding="utf-8").splitlines()[0]
        assert first == f"#!{sys.executable}" or first == f"#!{VENV / 'bin' / 'python'}", (name, first)


def test_the_install_holds_the_package_its_data_and_the_metadata_of_pyproject(workspace, installed):
    site = workspace.install / PACKAGE / "lib" / f"python{sys.version_info.major}.{sys.version_info.minor}" \
        / "site-packages"
    assert Path(installed["package_file"]) == site / PACKAGE / "__init__.py"
    assert Path(installed["msgs_file"]).is_relative_to(workspace.install / MSGS)
    assert Path(installed["metadata_path"]) == site
    # package data: every file pyproject.toml's patterns match, py.typed among them
    patterns = PYPROJECT["tool"]["setuptools"]["package-data"][PACKAGE]
    data = {p.relative_to(workspace.checkout / PACKAGE) for pattern in patterns
            for p in (workspace.checkout / PACKAGE).glob(pattern)}
    assert Path("py.typed") in data and Path("programs/sample.yaml") in data
    missing = sorted(str(p) for p in data if not (site / PACKAGE / p).is_file())
    assert missing == []
    # one source of metadata: pyproject.toml (setup.py reads it); package.xml's version agrees
    project = PYPROJECT["project"]
    assert installed["version"] == project["version"]
    assert set(project["dependencies"]) <= set(installed["requires"])
    manifest = (ROOT / PACKAGE_DIR / "package.xml").read_text(encoding="utf-8")
    assert re.search(r"<version>([^<]+)</version>", manifest).group(1) == project["version"]


def test_package_xml_names_a_rosdep_key_for_everything_the_code_imports():
    from test_layering import TREE
    manifest = (ROOT / PACKAGE_DIR / "package.xml").read_text(encoding="utf-8")
    depends = set(re.findall(r"<(?:exec_)?depend>([^<]+)</(?:exec_)?depend>", manifest))
    imported = {edge.target for edge in TREE.external} - set(sys.stdlib_module_names)
    ros = {m for m in imported if m == MSGS or (VENV / "share" / "ament_index" / "resource_index"
                                                / "packages" / m).is_file()}
    assert {"rclpy", "std_srvs", "sensor_msgs", "rosgraph_msgs", "diagnostic_msgs", MSGS} <= ros
    assert sorted(ros - depends) == [], "ROS packages imported but not in package.xml"
    python = imported - ros - NO_ROSDEP_KEY
    unknown = sorted(python - set(ROSDEP_KEYS))
    assert unknown == [], f"imports with no rosdep key known to this test: {unknown} (add it to package.xml)"
    assert sorted({ROSDEP_KEYS[m] for m in python} - depends) == [], "rosdep keys missing from package.xml"


def test_the_rig_nodes_publish_from_the_install_tree(workspace, tmp_path, ros_env, ros_probe):
    from diagnostic_msgs.msg import DiagnosticArray
    from rosgraph_msgs.msg import Clock
    from sensor_msgs.msg import Temperature
    from tbm_rig_msgs.msg import AccelBlock, BearingState, PlcState, VibrationBlock

    from tbm_rig_ros.bag import BagReader
    from tbm_rig_ros.nodes.qos import DATA_QOS, STATUS_QOS
    probe, spin = ros_probe
    accel = contract.accel_topic("dh5980_x")
    temperature = contract.temperature_topic(contract.BODY_PROBE)
    recorded = [contract.CLOCK, contract.PLC_STATE, contract.BEARING_STATE, contract.VIBRATION, accel, temperature]
    types = dict(zip(recorded, (Clock, PlcState, BearingState, VibrationBlock, AccelBlock, Temperature)))
    counts = {topic: 0 for topic in [*recorded, contract.DIAGNOSTICS]}

    def counter(topic):
        def on_message(_msg) -> None:
            counts[topic] += 1
        return on_message
    for topic, kind in types.items():
        probe.create_subscription(kind, topic, counter(topic), DATA_QOS, raw=True)
    probe.create_subscription(DiagnosticArray, contract.DIAGNOSTICS, counter(contract.DIAGNOSTICS), STATUS_QOS,
                              raw=True)
    env = node_env(workspace, ros_env)
    bag = tmp_path / "bag"
    topics = "[" + ", ".join(recorded) + "]"
    nodes = {
        "bearing_sim": ros2_run(workspace, env, tmp_path, "bearing_sim", "-p", "use_sim_time:=false",
                                "-p", "real_time_factor:=1.0", "-p", "vibration_model:=excitation"),
        "plc": ros2_run(workspace, env, tmp_path, "plc", "-p", "use_sim_time:=true"),
        "dh5980": ros2_run(workspace, env, tmp_path, "dh5980", "-p", "use_sim_time:=true", "-r", "__node:=dh5980_x",
                           "-p", "channel:=seat_x", "-p", "serial:=DH5980-X-0417"),
        "thermo": ros2_run(workspace, env, tmp_path, "thermo", "-p", "use_sim_time:=true"),
        "recorder": ros2_run(workspace, env, tmp_path, "recorder", "-p", "use_sim_time:=true",
                             "-p", f"output:={bag}", "-p", f"topics:={topics}"),
        "bridge": ros2_run(workspace, env, tmp_path, "bridge", "-p", "port:=0",
                           "-p", f"topics:=[{contract.PLC_STATE}]"),
    }
    try:
        wait_until(lambda: min(counts.values()) >= 5 or any(n.proc.poll() is not None for n in nodes.values()),
                   START_TIMEOUT_S, "every topic to publish 5 messages", spin)
        assert min(counts.values()) >= 5, (counts, {name: n.output()[-2000:] for name, n in nodes.items()})
        assert _bridge_serves_plc_states(nodes["bridge"]) >= 3
        # the message package the nodes run on is the install's, C libraries and Python extensions
        # (the recorder takes raw messages and may load none)
        for name, node in nodes.items():
            libraries = loaded_message_libraries(node.proc.pid)
            assert libraries or name == "recorder", name
            assert all(Path(lib).is_relative_to(workspace.install / MSGS) for lib in libraries), (name, libraries)
    finally:
        codes = {name: node.stop(timeout_s=20) for name, node in reversed(nodes.items())}
    assert codes == dict.fromkeys(nodes, 0), (codes, {name: n.output()[-2000:] for name, n in nodes.items()})
    with BagReader(bag) as reader:
        assert set(recorded) <= set(reader.topics)
        assert all(sum(1 for _ in reader.messages([topic])) > 0 for topic in recorded)


def _bridge_serves_plc_states(bridge: ChildProcess) -> int:
    """PLC states a Foxglove protocol client receives from the install's bridge (the bridge
    publishes no ROS topic: what it serves goes over its WebSocket)."""
    from nodes.test_bridge_client import FoxgloveClient
    port = re.search(r"on ws://127\.0\.0\.1:(\d+)", bridge.wait_for_line(r"serving .* on ws://", 30)).group(1)
    with FoxgloveClient(f"ws://127.0.0.1:{port}") as client:
        sid = client.subscribe(contract.PLC_STATE)
        client.wait_for(lambda: client.count(sid) >= 3, 30, "three PLC states over the bridge")
        return client.count(sid)


def test_the_player_plays_the_sample_bag_from_the_install_tree(workspace, tmp_path, ros_env, ros_probe):
    from tbm_rig_msgs.msg import PlcState

    from tbm_rig_ros.bag import BagReader
    from tbm_rig_ros.nodes.qos import DATA_QOS
    probe, spin = ros_probe
    sample = workspace.checkout / "bags" / "sample" / "bag"
    with BagReader(sample) as reader:
        expected = [m.data for m in reader.messages([contract.PLC_STATE])]
    got: list[bytes] = []
    probe.create_subscription(PlcState, contract.PLC_STATE, got.append, DATA_QOS, raw=True)
    player = ros2_run(workspace, node_env(workspace, ros_env), tmp_path, "player", "-p", f"bag:={sample}",
                      "-p", "rate:=20.0", "-p", f"topics:=[{contract.PLC_STATE}]", "-p", "wait_for_subscribers:=1")
    with player:
        wait_until(lambda: len(got) >= len(expected) or player.proc.poll() is not None, START_TIMEOUT_S,
                   "every PLC state of the sample bag", spin)
        assert player.proc.wait(timeout=30) == 0, player.output()
        player.wait_for_line(rf"finished: {len(expected)} messages played", timeout_s=5)
    wait_until(lambda: len(got) >= len(expected), 10, "the last PLC states", spin)
    assert got == expected


def test_the_command_line_runs_from_the_install_tree(workspace):
    result = subprocess.run([str(workspace.executable("tbm-rig")), "--help"], env=workspace.env,
                            cwd=workspace.root, capture_output=True, text=True, timeout=60, check=False)
    assert result.returncode == 0 and result.stdout.startswith("usage: tbm-rig"), result.stdout + result.stderr
