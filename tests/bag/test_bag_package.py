"""The bag package's public surface, and that it never pulls in rclpy."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import tbm_rig_ros.bag as bag

PACKAGE_DIR = Path(bag.__file__).parent

SCRIPT = """
import sys, struct, tempfile
from pathlib import Path
from tbm_rig_ros.bag import BagReader, BagWriter, CdrLayout, QosProfile, typestore_from_bag
path = Path(tempfile.mkdtemp()) / "b"
with BagWriter(path) as writer:
    writer.add_topic("/clock", "rosgraph_msgs/msg/Clock", [QosProfile()])
    writer.write("/clock", b"\\x00\\x01\\x00\\x00" + struct.pack("<iI", 3, 4), 10)
with BagReader(path) as reader:
    (message,) = reader.messages()
    assert CdrLayout([("clock.sec", "int32"), ("clock.nanosec", "uint32")]).read(message.data).values == [3, 4]
    store = typestore_from_bag(reader)
    assert store.deserialize_cdr(message.data, "rosgraph_msgs/msg/Clock").clock.nanosec == 4
assert "rclpy" not in sys.modules, sorted(m for m in sys.modules if "rcl" in m)
print("ok")
"""


def test_never_imports_rclpy():
    result = subprocess.run([sys.executable, "-c", SCRIPT], capture_output=True, text=True,
                            timeout=60, check=False)
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == "ok"


def test_no_module_mentions_rclpy_imports():
    for source in PACKAGE_DIR.glob("*.py"):
        text = source.read_text()
        assert "import rclpy" not in text and "from rclpy" not in text, source


def test_public_api():
    for name in ("BagWriter", "BagReader", "RawMessage", "BagError", "QosProfile", "TopicInfo",
                 "BagMetadata", "message_definition", "default_search_paths", "CdrLayout"):
        assert name in bag.__all__ and hasattr(bag, name)
    assert issubclass(bag.BagError, Exception)
    assert bag.RawMessage._fields == ("topic", "log_time_ns", "publish_time_ns", "sequence",
                                      "data")
