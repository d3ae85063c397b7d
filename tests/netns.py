"""Two "hosts" on one machine: two network namespaces joined by a veth pair, for tests that split
the rig's graph across hosts (tests/system/test_two_hosts.py).

Each namespace has `lo` and its end of the veth up, an address on a private /24 and the multicast
route 224.0.0.0/4 on the veth (Fast DDS discovers over multicast: without the route nothing is
found; the design notes, ecosystem-notes.md, "DDS across hosts"). Root and `ip` are needed;
`TwoHosts.create` raises `NamespacesUnavailable` naming the failing command and its stderr.
`TwoHosts.delete` stops every process still in either namespace (SIGINT, then SIGKILL) and
deletes both (the veth goes with them).
"""

from __future__ import annotations

import itertools
import json
import os
import shutil
import signal
import subprocess
import time
from collections.abc import Mapping
from dataclasses import dataclass

IP_TIMEOUT_S = 10.0
_pairs = itertools.count()


class NamespacesUnavailable(RuntimeError):
    """The namespaces cannot be made here (not root, no `ip`, no netns support)."""


@dataclass(frozen=True)
class Host:
    """One namespace: its name, its end of the veth and its address."""

    netns: str
    veth: str
    address: str

    def argv(self, env: Mapping[str, str], *command: str) -> list[str]:
        """`ip netns exec NS env K=V ... command`: `command` run in this namespace with `env` added."""
        return ["ip", "netns", "exec", self.netns, "env", *(f"{k}={v}" for k, v in env.items()), *command]

    def veth_bytes(self) -> tuple[int, int]:
        """(received, sent) bytes on this host's end of the veth."""
        out = _ip("-n", self.netns, "-s", "-j", "link", "show", "dev", self.veth)
        stats = json.loads(out)[0]["stats64"]
        return int(stats["rx"]["bytes"]), int(stats["tx"]["bytes"])

    def pids(self) -> list[int]:
        """The processes running in this namespace."""
        try:
            return [int(p) for p in _ip("netns", "pids", self.netns).split()]
        except NamespacesUnavailable:
            return []


class TwoHosts:
    """Hosts `a` and `b`, names unique to this process and call; `create()`, then `delete()`."""

    def __init__(self) -> None:
        tag = f"{os.getpid()}{next(_pairs)}"
        subnet = f"10.{200 + os.getpid() % 50}.{os.getpid() // 50 % 250}"
        self.a = Host(f"tbm-rig-{tag}-a", f"tbm{tag}a"[:15], f"{subnet}.1")
        self.b = Host(f"tbm-rig-{tag}-b", f"tbm{tag}b"[:15], f"{subnet}.2")
        self.created: list[str] = []

    def create(self) -> TwoHosts:
        if os.geteuid() != 0:
            raise NamespacesUnavailable(f"network namespaces need root; running as uid {os.geteuid()}")
        if shutil.which("ip") is None:
            raise NamespacesUnavailable("no `ip` command (iproute2) on PATH")
        try:
            for host in (self.a, self.b):
                _ip("netns", "add", host.netns)
                self.created.append(host.netns)
            self._link()
        except NamespacesUnavailable:
            self.delete()
            raise
        return self

    def _link(self) -> None:
        a, b = self.a, self.b
        _ip("link", "add", a.veth, "type", "veth", "peer", "name", b.veth)
        for host in (a, b):
            _ip("link", "set", host.veth, "netns", host.netns)
            _ip("-n", host.netns, "addr", "add", f"{host.address}/24", "dev", host.veth)
            _ip("-n", host.netns, "link", "set", "lo", "up")
            _ip("-n", host.netns, "link", "set", host.veth, "up")
            _ip("-n", host.netns, "route", "add", "224.0.0.0/4", "dev", host.veth)

    def delete(self, grace_s: float = 10.0) -> None:
        """Stop what still runs in the namespaces (SIGINT, SIGKILL after `grace_s`), delete them."""
        hosts = [h for h in (self.a, self.b) if h.netns in self.created]
        _signal_all(hosts, signal.SIGINT)
        deadline = time.monotonic() + grace_s
        while any(h.pids() for h in hosts) and time.monotonic() < deadline:
            time.sleep(0.05)  # polling the condition above
        _signal_all(hosts, signal.SIGKILL)
        for host in hosts:
            subprocess.run(["ip", "netns", "del", host.netns], capture_output=True, timeout=IP_TIMEOUT_S)
        self.created.clear()


def _ip(*args: str) -> str:
    command = ["ip", *args]
    try:
        done = subprocess.run(command, capture_output=True, text=True, timeout=IP_TIMEOUT_S)
    except (OSError, subprocess.TimeoutExpired) as exc:
        raise NamespacesUnavailable(f"`{' '.join(command)}` failed: {exc}") from None
    if done.returncode != 0:
        raise NamespacesUnavailable(f"`{' '.join(command)}` failed (exit code {done.returncode}): "
                                    f"{done.stderr.strip()}")
    return done.stdout


def _signal_all(hosts: list[Host], sig: signal.Signals) -> None:
    for pid in (p for host in hosts for p in host.pids()):
        try:
            os.kill(pid, sig)
        except ProcessLookupError:
            pass
