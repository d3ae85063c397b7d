"""`experiment.service_calls.call_service` with a fake executor, node and clients (no ROS): the same
request sent again, on a new client after two unanswered attempts on one, and a `ConductorError`
naming the service, the request id and the attempts when nothing answers. Against a real PLC:
tests/nodes/test_service_stress.py."""

from __future__ import annotations

from types import SimpleNamespace

import pytest

from tbm_rig_ros.experiment import service_calls
from tbm_rig_ros.experiment.errors import ConductorError
from tbm_rig_ros.experiment.service_calls import call_service


class Clock:
    def __init__(self) -> None:
        self.t = 0.0

    def monotonic(self) -> float:
        return self.t


class Future:
    def __init__(self) -> None:
        self.reply = None

    def done(self) -> bool:
        return self.reply is not None

    def result(self):
        return self.reply


class Client:
    """Answers the attempts the test's `answers(client, attempt)` says it does, one spin later."""

    def __init__(self, node, srv_type, srv_name, qos_profile, callback_group) -> None:
        self.node, self.srv_type, self.srv_name = node, srv_type, srv_name
        self.qos_profile, self.callback_group = qos_profile, callback_group
        self.index = len(node.created)
        self.sent: list = []
        self.pending: list[Future] = []
        self.removed: list[Future] = []
        self.destroyed = False

    def service_is_ready(self) -> bool:
        return self.node.clock.t >= self.node.ready_at.get(self.index, 0.0)

    def call_async(self, request) -> Future:
        assert not self.destroyed
        future = Future()
        self.sent.append(request)
        self.pending.append(future)
        if self.node.answers(self.index, len(self.sent)):
            self.node.to_answer.append((future, f"reply to {request.request_id} on client {self.index}"))
        return future

    def remove_pending_request(self, future: Future) -> None:
        self.pending.remove(future)
        self.removed.append(future)


class Node:
    def __init__(self, clock: Clock, answers, ready_at: dict[int, float] | None = None) -> None:
        self.clock, self.answers, self.ready_at = clock, answers, ready_at or {}
        self.created: list[Client] = []
        self.to_answer: list = []

    def create_client(self, srv_type, srv_name, *, qos_profile="qos", callback_group=None) -> Client:
        client = Client(self, srv_type, srv_name, qos_profile, callback_group)
        self.created.append(client)
        return client

    def destroy_client(self, client: Client) -> None:
        client.destroyed = True


class Executor:
    def __init__(self, node: Node) -> None:
        self.node = node

    def spin_once(self, timeout_sec: float) -> None:
        self.node.clock.t += max(timeout_sec, 0.001)
        for future, reply in self.node.to_answer:
            if not future.done():
                future.reply = reply
        self.node.to_answer.clear()


@pytest.fixture
def clock(monkeypatch) -> Clock:
    fake = Clock()
    monkeypatch.setattr(service_calls, "time", SimpleNamespace(monotonic=fake.monotonic))
    return fake


def setup(clock: Clock, answers, ready_at=None):
    node = Node(clock, answers, ready_at)
    first = node.create_client("Command", "/rig/plc/start_once", qos_profile="services", callback_group="group")
    return node, first, Executor(node), SimpleNamespace(request_id="conductor-1")


def test_an_answered_first_attempt_keeps_the_client(clock):
    node, first, executor, request = setup(clock, lambda client, attempt: True)
    replaced = []
    reply = call_service(executor, node, first, request, on_new_client=lambda *pair: replaced.append(pair))
    assert reply == "reply to conductor-1 on client 0"
    assert node.created == [first] and replaced == [] and not first.destroyed


def test_a_second_unanswered_attempt_makes_a_new_client_that_sends_the_same_request(clock):
    node, first, executor, request = setup(clock, lambda client, attempt: client == 1, ready_at={1: 5.0})
    replaced = []
    reply = call_service(executor, node, first, request, on_new_client=lambda *pair: replaced.append(pair))
    assert reply == "reply to conductor-1 on client 1"
    [_, second] = node.created
    assert replaced == [(first, second)]
    assert first.destroyed and not second.destroyed
    assert first.sent == [request, request] and second.sent == [request]     # the same request (id)
    assert first.pending == [] and len(first.removed) == 2                  # its attempts forgotten
    assert (second.srv_type, second.srv_name, second.qos_profile, second.callback_group) == (
        "Command", "/rig/plc/start_once", "services", "group")
    assert clock.t >= 5.0                                                  # waited for the service again


def test_nothing_answers_names_service_request_id_attempts_and_clients(clock):
    node, first, executor, request = setup(clock, lambda client, attempt: False)
    replaced = []
    with pytest.raises(ConductorError) as error:
        call_service(executor, node, first, request, timeout_s=30.0, reply_timeout_s=1.0,
                     on_new_client=lambda *pair: replaced.append(pair))
    # attempts wait 1, 2, 4, 8, then the rest of the 30 s: five attempts, a new client every two
    assert str(error.value) == ("no reply from /rig/plc/start_once (request_id='conductor-1') "
                                "after 5 attempts on 3 clients within 30 s")
    assert [len(c.sent) for c in node.created] == [2, 2, 1]
    assert [old for old, _ in replaced] == node.created[:2] and [new for _, new in replaced] == node.created[1:]
    assert all(c.pending == [] for c in node.created)
    assert [c.destroyed for c in node.created] == [True, True, False]      # the caller keeps the live one


def test_a_new_client_that_never_sees_the_service_fails_within_the_timeout(clock):
    node, first, executor, request = setup(clock, lambda client, attempt: False, ready_at={1: 1e9})
    with pytest.raises(ConductorError, match=r"after 2 attempts on 2 clients within 10 s"):
        call_service(executor, node, first, request, timeout_s=10.0)
    assert clock.t < 11.0


def test_a_late_reply_to_an_earlier_attempt_on_the_live_client_wins(clock):
    node, first, executor, request = setup(clock, lambda client, attempt: False)
    calls = []

    def answers(client, attempt):
        calls.append((client, attempt))
        if attempt == 2:  # the first attempt's reply comes during the second's wait
            node.to_answer.append((node.created[client].pending[0], "late reply to attempt 1"))
        return False
    node.answers = answers
    assert call_service(executor, node, first, request) == "late reply to attempt 1"
    assert node.created == [first] and calls == [(0, 1), (0, 2)]
