"""Request ids: a repeat is answered from the log and nothing runs twice; the resend schedule.
Expected values are written by hand."""

import pytest

from tbm_rig_ros.plc import PlcInputError
from tbm_rig_ros.plc.requests import REQUEST_ID_CHARS_MAX, RequestLog, ResendSchedule, new_request_id


class Counter:
    def __init__(self) -> None:
        self.runs = 0

    def __call__(self) -> str:
        self.runs += 1
        return f"started ({self.runs})"


def test_a_repeated_id_is_answered_with_the_first_reply_and_not_executed_again():
    log, start = RequestLog(), Counter()
    first = log.answer("start_once", "conductor-1", "", start)
    again = log.answer("start_once", "conductor-1", "", start)
    assert (first.reply, first.repeated) == ("started (1)", False)
    assert (again.reply, again.repeated) == ("started (1)", True)
    assert start.runs == 1


def test_new_ids_and_the_empty_id_are_executed_every_time():
    log, start = RequestLog(), Counter()
    assert log.answer("start_once", "a", "", start).reply == "started (1)"
    assert log.answer("start_once", "b", "", start).reply == "started (2)"
    assert log.answer("start_once", "", "", start).reply == "started (3)"
    assert log.answer("start_once", "", "", start).reply == "started (4)"
    assert len(log) == 2   # the empty id is not remembered


def test_the_same_id_on_another_service_is_another_request():
    log, start, program = RequestLog(), Counter(), Counter()
    log.answer("start_once", "x", "", start)
    assert not log.answer("run_program", "x", "yaml", program).repeated
    assert (start.runs, program.runs) == (1, 1)


def test_an_id_reused_for_another_request_is_refused_naming_it():
    log, program = RequestLog(), Counter()
    log.answer("run_program", "c-7", "digest-a", program)
    with pytest.raises(PlcInputError, match=r"run_program: request_id='c-7' refused: already used for "
                                            r"another request"):
        log.answer("run_program", "c-7", "digest-b", program)
    assert program.runs == 1


def test_the_oldest_ids_are_forgotten_beyond_the_capacity():
    log, start = RequestLog(remembered=2), Counter()
    for request_id in ("a", "b", "c"):
        log.answer("start_once", request_id, "", start)
    assert len(log) == 2
    assert log.answer("start_once", "c", "", start).repeated
    assert not log.answer("start_once", "a", "", start).repeated   # forgotten: executed again
    assert start.runs == 4


@pytest.mark.parametrize("remembered", [0, 100_001, 2.5, True])
def test_a_capacity_out_of_range_is_refused_naming_the_value(remembered):
    with pytest.raises(PlcInputError, match=rf"remembered={remembered!r} refused: allowed an integer in 1–100000"):
        RequestLog(remembered)


@pytest.mark.parametrize("request_id", ["x" * (REQUEST_ID_CHARS_MAX + 1), "a\nb"])
def test_an_id_too_long_or_unprintable_is_refused_naming_it(request_id):
    with pytest.raises(PlcInputError, match=r"request_id=.* refused: allowed 0–128 printable characters"):
        RequestLog().answer("start_once", request_id, "", Counter())


def test_new_request_ids_name_the_caller_and_differ():
    first, second = new_request_id("tbm_rig_conductor"), new_request_id("tbm_rig_conductor")
    assert first.startswith("tbm_rig_conductor-") and len(first) == len("tbm_rig_conductor-") + 32
    assert first != second


def test_the_resend_schedule_doubles_its_wait_and_gives_up_past_its_limit():
    schedule = ResendSchedule(first_s=0.1, give_up_s=1.0)
    assert schedule.next_delay_s(1, 0.1) == pytest.approx(0.1)
    assert schedule.next_delay_s(2, 0.2) == pytest.approx(0.2)
    assert schedule.next_delay_s(3, 0.4) == pytest.approx(0.4)
    assert schedule.next_delay_s(4, 0.8) is None                 # 0.8 s + 0.8 s > 1 s


@pytest.mark.parametrize(("field", "value", "allowed"), [("first_s", 0.0, "0.001–10 s"),
                                                         ("give_up_s", 601.0, "0–600 s")])
def test_a_resend_schedule_out_of_range_is_refused_naming_field_range_and_value(field, value, allowed):
    with pytest.raises(PlcInputError, match=rf"{field}={value!r} refused: allowed {allowed}"):
        ResendSchedule(**{field: value})
