"""Service calls that are answered, or fail naming the service and the request id: never a silent drop.

`rclpy.Client.service_is_ready` says the server is visible to this client, not that the server
has matched this client's reply reader: discovery of a service's two endpoints is not atomic, and
a Fast DDS server (rmw_fastrtps_cpp 8.4) whose reply writer has not matched that reader within its
`max_blocking_time` (100 ms) does not send the reply (rclpy only warns, once). A fresh client's
first call can therefore go unanswered however long it waits. `call_service` sends the request
again after `reply_timeout_s`, then after twice that, … until `timeout_s`: only for requests safe
to repeat, that is an e-stop or a stop, a request the server executes by state (the simulator's
start), or one carrying a request id that the server de-duplicates (`plc.requests`: the PLC's
`~/start_once` and `~/run_program`). Every attempt's future stays pending: the first reply wins.
"""

from __future__ import annotations

import time
from typing import Callable

from tbm_rig_ros.experiment.errors import ConductorError

REPLY_TIMEOUT_S = 1.0  # the first attempt's wait for a reply; each further attempt waits twice as long
SPIN_SLICE_S = 0.05


def spin_until(executor, condition: Callable[[], bool], timeout_s: float, what: str,
               alive: Callable[[], None] = lambda: None) -> None:
    """Spin `executor` until `condition()`; `ConductorError` naming `what` after `timeout_s`.
    `alive()` is called each turn (it raises if the graph died)."""
    deadline = time.monotonic() + timeout_s
    while not condition():
        alive()
        if time.monotonic() > deadline:
            raise ConductorError(f"timed out after {timeout_s:g} s waiting for {what}")
        executor.spin_once(timeout_sec=SPIN_SLICE_S)


def request_id_of(request) -> str:
    return str(getattr(request, "request_id", "") or "")


def call_service(executor, client, request, timeout_s: float = 30.0,
                 alive: Callable[[], None] = lambda: None,
                 reply_timeout_s: float = REPLY_TIMEOUT_S):
    """The reply of `client` to `request`: wait for the service, send, and send the same request
    again while no reply came (see the module). `ConductorError` naming the service, the request
    id and the attempts when none came within `timeout_s` (besides the wait for the service)."""
    spin_until(executor, client.service_is_ready, timeout_s, f"service {client.srv_name}", alive)
    deadline = time.monotonic() + timeout_s
    futures = []
    wait_s = reply_timeout_s
    try:
        while time.monotonic() < deadline:
            futures.append(client.call_async(request))
            answered = _first_done(executor, futures, min(wait_s, deadline - time.monotonic()), alive)
            if answered is not None:
                return answered.result()
            wait_s *= 2.0
    finally:
        for future in futures:
            if not future.done():
                client.remove_pending_request(future)
    raise ConductorError(f"no reply from {client.srv_name} (request_id={request_id_of(request)!r}) "
                         f"after {len(futures)} attempts within {timeout_s:g} s")


def _first_done(executor, futures: list, wait_s: float, alive: Callable[[], None]):
    end = time.monotonic() + max(0.0, wait_s)
    while True:
        done = next((f for f in futures if f.done()), None)
        if done is not None or time.monotonic() >= end:
            return done
        alive()
        executor.spin_once(timeout_sec=min(SPIN_SLICE_S, max(0.0, end - time.monotonic())))
