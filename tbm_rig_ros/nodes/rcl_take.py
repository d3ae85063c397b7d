"""Take serialized messages with the whole rmw message info, publisher GID included.

rclpy's `take_message` returns the source and receive timestamps and the publication sequence
number, but not the publisher's GID, and publication sequence numbers count per publisher: with
two publishers on one topic, or a restarted one, they jump back and forth. So the recorder takes
its messages itself, through rcl's C API (`rcl_take_serialized_message`, rcl Jazzy, ABI of
`rmw_message_info_t` with `RMW_GID_STORAGE_SIZE` 16), on the `rcl_subscription_t` that rclpy
created. The byte layout below is transcribed from rmw/types.h and rcutils/allocator.h of Jazzy.
"""

from __future__ import annotations

import ctypes
import ctypes.util
from collections.abc import Iterator
from pathlib import Path
from typing import NamedTuple

from tbm_rig_ros.nodes.errors import NodeError

RCL_RET_OK = 0
RCL_RET_SUBSCRIPTION_TAKE_FAILED = 401  # rcl/types.h: nothing to take
RMW_GID_STORAGE_SIZE = 16               # rmw/types.h (Jazzy)
INITIAL_CAPACITY_BYTES = 1 << 16        # the rmw grows the buffer when a message is larger


class _Allocator(ctypes.Structure):
    _fields_ = [("allocate", ctypes.c_void_p), ("deallocate", ctypes.c_void_p),
                ("reallocate", ctypes.c_void_p), ("zero_allocate", ctypes.c_void_p),
                ("state", ctypes.c_void_p)]


class _SerializedMessage(ctypes.Structure):
    _fields_ = [("buffer", ctypes.POINTER(ctypes.c_uint8)), ("buffer_length", ctypes.c_size_t),
                ("buffer_capacity", ctypes.c_size_t), ("allocator", _Allocator)]


class _Gid(ctypes.Structure):
    _fields_ = [("implementation_identifier", ctypes.c_char_p),
                ("data", ctypes.c_uint8 * RMW_GID_STORAGE_SIZE)]


class _MessageInfo(ctypes.Structure):
    _fields_ = [("source_timestamp", ctypes.c_int64), ("received_timestamp", ctypes.c_int64),
                ("publication_sequence_number", ctypes.c_uint64),
                ("reception_sequence_number", ctypes.c_uint64),
                ("publisher_gid", _Gid), ("from_intra_process", ctypes.c_bool)]


class Taken(NamedTuple):
    """One message as taken: CDR bytes, publisher GID, its sequence number, send time (ns).
    A tuple, not a dataclass: built once per message at tens of thousands per second."""

    data: bytes
    publisher_gid: bytes
    sequence: int
    source_timestamp_ns: int


def _loaded_library(name: str) -> ctypes.CDLL:
    """The copy of `lib<name>.so` this process already has mapped (rclpy's), else the loader's."""
    for line in Path("/proc/self/maps").read_text().splitlines():
        path = line.split()[-1]
        if Path(path).name == f"lib{name}.so":
            return ctypes.CDLL(path)
    found = ctypes.util.find_library(name)
    if found is None:
        raise OSError(f"lib{name}.so is not loaded and not on the library path")
    return ctypes.CDLL(found)


def _rmw_library() -> ctypes.CDLL:
    """The rmw rcl calls: the dispatcher where there is one, else Fast DDS's (this venv's rcl
    links librmw_fastrtps_cpp directly)."""
    for name in ("rmw_implementation", "rmw_fastrtps_cpp"):
        try:
            return _loaded_library(name)
        except OSError:
            continue
    raise OSError("neither librmw_implementation.so nor librmw_fastrtps_cpp.so is loaded")


class _Rcl:
    """The four C functions used, with their signatures."""

    def __init__(self) -> None:
        import rclpy.impl.implementation_singleton  # noqa: F401  maps librcl into the process
        rcl, rcutils = _loaded_library("rcl"), _loaded_library("rcutils")
        self.take = rcl.rcl_take_serialized_message
        self.take.argtypes = [ctypes.c_void_p, ctypes.POINTER(_SerializedMessage),
                              ctypes.POINTER(_MessageInfo), ctypes.c_void_p]
        self.take.restype = ctypes.c_int
        self.default_allocator = rcutils.rcutils_get_default_allocator
        self.default_allocator.restype = _Allocator
        self.array_init = rcutils.rcutils_uint8_array_init
        self.array_init.argtypes = [ctypes.POINTER(_SerializedMessage), ctypes.c_size_t,
                                    ctypes.POINTER(_Allocator)]
        self.array_fini = rcutils.rcutils_uint8_array_fini
        self.array_fini.argtypes = [ctypes.POINTER(_SerializedMessage)]
        self.reset_error = rcutils.rcutils_reset_error
        self.publisher_rmw_handle = rcl.rcl_publisher_get_rmw_handle
        self.publisher_rmw_handle.argtypes = [ctypes.c_void_p]
        self.publisher_rmw_handle.restype = ctypes.c_void_p
        self.gid_for_publisher = _rmw_library().rmw_get_gid_for_publisher
        self.gid_for_publisher.argtypes = [ctypes.c_void_p, ctypes.POINTER(_Gid)]
        self.gid_for_publisher.restype = ctypes.c_int


_RCL: _Rcl | None = None


def _rcl() -> _Rcl:
    global _RCL
    if _RCL is None:
        _RCL = _Rcl()
    return _RCL


def publisher_gid(publisher) -> bytes:
    """The GID of an rclpy publisher's DDS writer, as the recorder's takes report it
    (`rcl_publisher_get_rmw_handle`, `rmw_get_gid_for_publisher`)."""
    rcl, gid = _rcl(), _Gid()
    with publisher.handle:
        rmw_handle = rcl.publisher_rmw_handle(publisher.handle.pointer)
        if not rmw_handle or rcl.gid_for_publisher(rmw_handle, ctypes.byref(gid)) != RCL_RET_OK:
            rcl.reset_error()
            raise NodeError(f"no GID for the publisher of {publisher.topic_name}")
    return bytes(gid.data)


class SerializedTaker:
    """Takes from one rclpy subscription (created with raw=True) with full message info."""

    def __init__(self, subscription) -> None:
        self._subscription = subscription
        self._rcl = _rcl()
        self._message = _SerializedMessage()
        self._info = _MessageInfo()
        allocator = self._rcl.default_allocator()
        if self._rcl.array_init(ctypes.byref(self._message), INITIAL_CAPACITY_BYTES,
                                ctypes.byref(allocator)) != RCL_RET_OK:
            raise MemoryError("rcutils_uint8_array_init failed for the recorder's take buffer")

    def take_queued(self, limit: int) -> Iterator[Taken]:
        """The queued messages, up to `limit`, each as it is taken."""
        handle, rcl = self._subscription.handle, self._rcl
        take, message, info = rcl.take, self._message, self._info
        message_ref, info_ref = ctypes.byref(message), ctypes.byref(info)
        gid_address = ctypes.addressof(info.publisher_gid.data)
        with handle:
            pointer = handle.pointer
            for _ in range(limit):
                ret = take(pointer, message_ref, info_ref, None)
                if ret != RCL_RET_OK:
                    self._failed(ret)
                    return
                yield Taken(ctypes.string_at(message.buffer, message.buffer_length),
                            ctypes.string_at(gid_address, RMW_GID_STORAGE_SIZE),
                            info.publication_sequence_number, info.source_timestamp)

    def _failed(self, ret: int) -> None:
        """Nothing to take (the normal end of a drain), or an rcl error (`NodeError`)."""
        self._rcl.reset_error()
        if ret != RCL_RET_SUBSCRIPTION_TAKE_FAILED:
            raise NodeError(f"rcl_take_serialized_message on {self._subscription.topic_name} "
                               f"returned {ret}")

    def close(self) -> None:
        """Free the take buffer (idempotent)."""
        if self._message.buffer:
            self._rcl.array_fini(ctypes.byref(self._message))
            self._message.buffer = None
