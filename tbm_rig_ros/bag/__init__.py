"""rosbag2-compatible bag directories (MCAP storage, metadata version 9), pure Python.

Nothing here imports rclpy: bags are written from already-serialized CDR bytes (what
rclpy raw subscriptions deliver) and read back with the bag's own schemas.

    with BagWriter(Path("bags/run1"), custom_data={"rig": "A"}) as bag:
        bag.add_topic("/rig/accel", "tbm_rig_msgs/msg/AccelBlock", [QosProfile()])
        bag.write("/rig/accel", cdr_bytes, log_time_ns, sequence=seq)

    with BagReader(Path("bags/run1")) as bag:
        layout = CdrLayout.of_type("tbm_rig_msgs/msg/AccelBlock", bag.schema("/rig/accel"))
        for msg in bag.messages(["/rig/accel"]):
            samples = layout.read(msg.data).value("samples_mps2")
"""

from .cdr import CdrLayout, CdrReading
from .errors import BagError
from .info import bag_info
from .metadata import BagMetadata, FileInfo, TopicInfo, read_metadata, write_metadata
from .qos import DURATION_INFINITE_NS, QosProfile
from .reader import BagReader, MessageBatch, RawMessage
from .recover import FileRecovery, RecoveryReport, recover_bag
from .schema import default_search_paths, message_definition, type_hash
from .typestore import typestore_from_bag
from .writer import BagWriter, PartialWrite

__all__ = [
    "DURATION_INFINITE_NS",
    "BagError",
    "BagMetadata",
    "BagReader",
    "BagWriter",
    "PartialWrite",
    "CdrLayout",
    "CdrReading",
    "FileInfo",
    "FileRecovery",
    "MessageBatch",
    "QosProfile",
    "RawMessage",
    "RecoveryReport",
    "TopicInfo",
    "bag_info",
    "default_search_paths",
    "message_definition",
    "read_metadata",
    "recover_bag",
    "type_hash",
    "typestore_from_bag",
    "write_metadata",
]
