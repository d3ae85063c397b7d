"""Service replies that reach the client, or are reported lost by name: never a silent drop.

Fast DDS (rmw_fastrtps_cpp 8.4) sends a reply only once the server's reply writer has matched the
client's reply reader, waiting for that at most the writer's `max_blocking_time` (100 ms). The
two endpoints of a service are discovered one by one, and a fresh client's `service_is_ready`
looks only at its own side; so a client calling right after discovery can be answered before the
server has matched its reply reader, and when that match takes longer than 100 ms (a loaded
host) rmw returns RMW_RET_TIMEOUT, rclpy turns it into a RuntimeWarning "failed to send response
(timeout)" (printed once per process) and the reply is gone: the client waits for ever.

`Replies.serve` creates a service whose `send_response` (which both rclpy executors call after
the callback) catches that warning: the reply is kept and sent again on the steady clock
(`plc.requests.ResendSchedule`: 0.1 s, 0.2 s, … for 10 s), each failure and the final give-up
logged as an error naming the service, the request id and the request's sequence number. The
request was executed once, whatever happens to its reply; a client that retries with the same
request id (`experiment.service_calls`) gets the same reply from the server's request log.
"""

from __future__ import annotations

import time
import warnings
from dataclasses import dataclass

from rclpy.clock import Clock as RosClock
from rclpy.clock import ClockType

from tbm_rig_ros.plc.requests import ResendSchedule

UNSENT_WARNING = "failed to send response"  # rclpy's RuntimeWarning when rmw did not send a reply
RESEND = ResendSchedule()


@dataclass
class _Unsent:
    service: object
    send: object
    response: object
    header: object
    request_id: str
    first_s: float          # monotonic time of the first send
    attempts: int           # sends that failed so far
    due_s: float            # monotonic time of the next send


class Replies:
    """The services of `node` whose replies are sent again until they go out (see the module)."""

    def __init__(self, node, schedule: ResendSchedule = RESEND) -> None:
        self.node = node
        self.schedule = schedule
        self.unsent: list[_Unsent] = []
        self.lost = 0                                   # replies given up on
        self._answering: dict[str, str] = {}            # service name → request id being answered
        self._timer = node.create_timer(schedule.first_s, self._resend_due,
                                        clock=RosClock(clock_type=ClockType.STEADY_TIME))

    def serve(self, srv_type, name: str, handler):
        """`node.create_service(srv_type, name, …)` whose replies are sent again (see the module)."""
        def noted(request, response):
            self._answering[name] = str(getattr(request, "request_id", ""))
            return handler(request, response)
        service = self.node.create_service(srv_type, name, noted)
        send = service.send_response

        def send_response(response, header) -> None:
            unsent = _Unsent(service, send, response, header, self._answering.get(name, ""),
                             time.monotonic(), 0, 0.0)
            self._attempt(unsent)
        service.send_response = send_response
        return service

    def _attempt(self, unsent: _Unsent) -> None:
        failure = _send(unsent.send, unsent.response, unsent.header)
        if failure is None:
            if unsent.attempts:
                self._log_sent(unsent)
            return
        unsent.attempts += 1
        now_s = time.monotonic()
        delay_s = self.schedule.next_delay_s(unsent.attempts, now_s - unsent.first_s)
        if delay_s is None:
            self.lost += 1
            self.node.get_logger().error(f"{self._what(unsent)}: reply not sent, given up after "
                                         f"{unsent.attempts} attempts in {now_s - unsent.first_s:.2f} s "
                                         f"({failure}); the client must call again")
            return
        unsent.due_s = now_s + delay_s
        self.unsent.append(unsent)
        self.node.get_logger().error(f"{self._what(unsent)}: reply not sent (attempt {unsent.attempts}: "
                                     f"{failure}); sending it again in {delay_s:.2f} s")

    def _resend_due(self) -> None:
        if not self.unsent:
            return
        now_s = time.monotonic()
        due = [u for u in self.unsent if u.due_s <= now_s]
        self.unsent = [u for u in self.unsent if u.due_s > now_s]
        for unsent in due:
            self._attempt(unsent)

    def _log_sent(self, unsent: _Unsent) -> None:
        self.node.get_logger().warning(f"{self._what(unsent)}: reply sent at attempt {unsent.attempts + 1}, "
                                       f"{time.monotonic() - unsent.first_s:.2f} s after the first")

    @staticmethod
    def _what(unsent: _Unsent) -> str:
        sequence = getattr(getattr(unsent.header, "request_id", unsent.header), "sequence_number", "?")
        return (f"{unsent.service.service_name} request_id={unsent.request_id!r} "  # type: ignore[attr-defined]
                f"(sequence {sequence})")


def _send(send, response, header) -> str | None:
    """Send the reply; the reason when rmw did not (other warnings are passed on)."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        send(response, header)
    failure = None
    for warning in caught:
        if issubclass(warning.category, RuntimeWarning) and UNSENT_WARNING in str(warning.message):
            failure = str(warning.message)
        else:
            warnings.warn_explicit(warning.message, warning.category, warning.filename, warning.lineno)
    return failure
