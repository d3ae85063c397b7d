"""Service calls that are answered, or fail naming the service and the request id: never a silent drop.

`rclpy.Client.service_is_ready` says the server is visible to this client, not that the server
has matched this client's reply reader: discovery of a service's two endpoints is not atomic, and
a Fast DDS server (rmw_fastrtps_cpp 8.4) whose reply writer has not matched that reader within its
`max_blocking_time` (100 ms) does not send the reply (rclpy only warns, once). A fresh client's
first call can therefore go unanswered however long it waits. `call_service` sends the request
again after `reply_timeout_s`, then after twice that, … until `timeout_s`: only for requests safe
to repeat, that is an e-stop or a stop, a request the server executes by state (the simulator's
start), or one carrying a request id that the server de-duplicates (`plc.requests`: the PLC's
`~/start_once` and `~/run_program`). Every attempt's future on the live client stays pending: the
first reply wins.

Worse, rmw_fastrtps's `rmw_send_response` returns OK and writes nothing when the server's
service listener no longer maps the client's reply reader (`check_for_subscription` → GONE: the
entry, added at each request taken, is dropped when the server's side unmatches the client's
reply reader or request writer): the server believes it answered. While the server's side stays
unmatched from those endpoints, requests sent again on them are dropped or not delivered at all
(one such call on a loaded host went unanswered through five attempts). So after `RECREATE_AFTER` unanswered
attempts on one client `call_service` destroys it, creates a new one of the same type and name
on the same node (new endpoints, matched afresh), waits for the service again and sends the same
request (same request id) on it; `on_new_client(old, new)` lets the owner keep its reference to
the live client.
"""

from __future__ import annotations

import time
from typing import Callable

from tbm_rig_ros.experiment.errors import ConductorError

REPLY_TIMEOUT_S = 1.0  # the first attempt's wait for a reply; each further attempt waits twice as long
RECREATE_AFTER = 2     # unanswered attempts on one client before it is replaced by a new one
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


def call_service(executor, node, client, request, timeout_s: float = 30.0,
                 alive: Callable[[], None] = lambda: None,
                 reply_timeout_s: float = REPLY_TIMEOUT_S,
                 on_new_client: Callable[[object, object], None] = lambda old, new: None,
                 recreate_after: int = RECREATE_AFTER):
    """The reply of `client` (created on `node`) to `request`: wait for the service, send, and
    send the same request again while no reply came, on a new client after every `recreate_after`
    unanswered attempts on one (see the module; `on_new_client(old, new)` is called each time the
    client is replaced, the old one already destroyed). `ConductorError` naming the service, the
    request id, the attempts and the clients when none came within `timeout_s` (besides the first
    wait for the service)."""
    spin_until(executor, client.service_is_ready, timeout_s, f"service {client.srv_name}", alive)
    deadline = time.monotonic() + timeout_s
    futures: list = []   # the live client's pending attempts
    attempts = 0
    clients = 1
    wait_s = reply_timeout_s
    try:
        while time.monotonic() < deadline:
            if len(futures) >= recreate_after:
                client = _recreate(node, client, futures, on_new_client)
                futures = []
                clients += 1
                if not _wait_ready(executor, client, deadline, alive):
                    break
            futures.append(client.call_async(request))
            attempts += 1
            answered = _first_done(executor, futures, min(wait_s, deadline - time.monotonic()), alive)
            if answered is not None:
                return answered.result()
            wait_s *= 2.0
    finally:
        _forget(client, futures)
    raise ConductorError(f"no reply from {client.srv_name} (request_id={request_id_of(request)!r}) "
                         f"after {attempts} attempts on {clients} clients within {timeout_s:g} s")


def _recreate(node, client, futures: list, on_new_client: Callable[[object, object], None]):
    """A new client of `client`'s type and name on `node`; `client` destroyed."""
    _forget(client, futures)
    node.destroy_client(client)
    new = node.create_client(client.srv_type, client.srv_name, qos_profile=client.qos_profile,
                             callback_group=client.callback_group)
    on_new_client(client, new)
    return new


def _forget(client, futures: list) -> None:
    for future in futures:
        if not future.done():
            client.remove_pending_request(future)


def _wait_ready(executor, client, deadline: float, alive: Callable[[], None]) -> bool:
    while not client.service_is_ready():
        alive()
        if time.monotonic() >= deadline:
            return False
        executor.spin_once(timeout_sec=min(SPIN_SLICE_S, max(0.0, deadline - time.monotonic())))
    return True


def _first_done(executor, futures: list, wait_s: float, alive: Callable[[], None]):
    end = time.monotonic() + max(0.0, wait_s)
    while True:
        done = next((f for f in futures if f.done()), None)
        if done is not None or time.monotonic() >= end:
            return done
        alive()
        executor.spin_once(timeout_sec=min(SPIN_SLICE_S, max(0.0, end - time.monotonic())))
