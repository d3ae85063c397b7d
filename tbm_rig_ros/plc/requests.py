"""Request ids: a command repeated with the same id is answered, not executed again (no ROS).

A service reply can be lost (`nodes.plc`: Fast DDS drops a reply whose client's reply reader the
server has not matched yet), so a client that got no reply sends the same request again. For a
request that is not safe to repeat (`start` resets a latched e-stop, `run_program` starts a
programme) the server keeps what it answered, per service and request id, in a `RequestLog`: a
repeat is answered with the first reply and nothing runs twice. An empty id is executed every
time (a hand-made `ros2 service call`).

| name              | what                                                                  |
|-------------------|-----------------------------------------------------------------------|
| `RequestLog`      | service, request id → (fingerprint of the request, the reply given)   |
| `new_request_id`  | a fresh id naming its caller                                          |
| `ResendSchedule`  | when a server sends a reply again that rmw did not send (and gives up) |
"""

from __future__ import annotations

import uuid
from collections import OrderedDict
from collections.abc import Callable
from dataclasses import dataclass
from typing import Generic, TypeVar

from tbm_rig_ros.plc.errors import PlcInputError

REQUEST_ID_CHARS_MAX = 128
REMEMBERED_MAX = 100_000
RESEND_FIRST_S_RANGE = (0.001, 10.0)
RESEND_GIVE_UP_S_RANGE = (0.0, 600.0)
Reply = TypeVar("Reply")


def check_request_id(request_id: str) -> str:
    """`request_id` as given when it is at most REQUEST_ID_CHARS_MAX printable characters."""
    if not isinstance(request_id, str) or len(request_id) > REQUEST_ID_CHARS_MAX \
            or not request_id.isprintable():
        raise PlcInputError(f"request_id={request_id!r} refused: allowed 0–{REQUEST_ID_CHARS_MAX} "
                            "printable characters")
    return request_id


def new_request_id(caller: str) -> str:
    """A fresh request id, `<caller>-<32 hex digits>` (uuid4: unique across callers and runs)."""
    return check_request_id(f"{caller}-{uuid.uuid4().hex}")


@dataclass(frozen=True)
class Answered(Generic[Reply]):
    """What a request was answered with: `reply`, for a request of fingerprint `fingerprint`."""

    fingerprint: str
    reply: Reply


@dataclass(frozen=True)
class Outcome(Generic[Reply]):
    """A request's reply, and whether it was a repeat answered from the log (nothing executed)."""

    reply: Reply
    repeated: bool


class RequestLog(Generic[Reply]):
    """The replies given to the last `remembered` requests with an id (oldest forgotten first).

    `answer(service, request_id, fingerprint, execute)` runs `execute()` for a new id and keeps
    its reply; a repeat of the id with the same fingerprint gets that reply without running
    anything; the id reused for another request (another fingerprint) is refused.
    """

    def __init__(self, remembered: int = 1024) -> None:
        if isinstance(remembered, bool) or not isinstance(remembered, int) \
                or not 1 <= remembered <= REMEMBERED_MAX:
            raise PlcInputError(f"remembered={remembered!r} refused: allowed an integer in "
                                f"1–{REMEMBERED_MAX}")
        self.remembered = remembered
        self._answered: OrderedDict[tuple[str, str], Answered[Reply]] = OrderedDict()

    def __len__(self) -> int:
        return len(self._answered)

    def answer(self, service: str, request_id: str, fingerprint: str,
               execute: Callable[[], Reply]) -> Outcome[Reply]:
        """The reply to this request: `execute()`'s, or for a repeat the first one's."""
        if not check_request_id(request_id):
            return Outcome(execute(), repeated=False)
        key = (service, request_id)
        known = self._answered.get(key)
        if known is not None:
            return Outcome(self._repeat(service, request_id, known, fingerprint), repeated=True)
        reply = execute()
        self._answered[key] = Answered(fingerprint, reply)
        while len(self._answered) > self.remembered:
            self._answered.popitem(last=False)
        return Outcome(reply, repeated=False)

    @staticmethod
    def _repeat(service: str, request_id: str, known: Answered[Reply], fingerprint: str) -> Reply:
        if known.fingerprint != fingerprint:
            raise PlcInputError(f"{service}: request_id={request_id!r} refused: already used for "
                                "another request (allowed: a new id for each new request)")
        return known.reply


@dataclass(frozen=True)
class ResendSchedule:
    """A reply rmw did not send (its client's reply reader not yet matched) is sent again
    `first_s` after the failed send, then after twice that, and so on, until `give_up_s` have
    passed since the first send: then the server gives up (and says so)."""

    first_s: float = 0.1
    give_up_s: float = 10.0

    def __post_init__(self) -> None:
        for name, (low, high) in (("first_s", RESEND_FIRST_S_RANGE), ("give_up_s", RESEND_GIVE_UP_S_RANGE)):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not low <= value <= high:
                raise PlcInputError(f"{name}={value!r} refused: allowed {low:g}–{high:g} s")

    def next_delay_s(self, attempts: int, elapsed_s: float) -> float | None:
        """The wait before attempt `attempts` + 1, `attempts` sends having failed `elapsed_s`
        after the first; None: give up."""
        delay_s = self.first_s * 2.0 ** max(0, attempts - 1)
        return None if elapsed_s + delay_s > self.give_up_s else delay_s
