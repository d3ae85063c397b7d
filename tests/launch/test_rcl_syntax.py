"""`launch.rcl_syntax`: the exact `-p name:=value` text, and that rcl reads it back as meant."""
from __future__ import annotations

import math

import pytest
from rcl_params import rcl_reads

from tbm_rig_ros.launch.rcl_syntax import (format_parameter_value, list_kind, param_arg, param_args,
                                           remap_arg, ros_args)


@pytest.mark.parametrize(
    ("value", "text"),
    [
        (True, "true"),
        (False, "false"),
        (5000, "5000"),
        (-3, "-3"),
        (5000.0, "5000.0"),
        (-0.5, "-0.5"),
        (1e20, "1.0e+20"),
        (2.5e-7, "2.5e-07"),
        (math.inf, ".inf"),
        (-math.inf, "-.inf"),
        (math.nan, ".nan"),
        ("abc", "abc"),
        ("/rig/plc/state", "/rig/plc/state"),
        ("runs/up/rig", "runs/up/rig"),
        ("", '""'),
        ("5", '"5"'),
        ("1.5", '"1.5"'),
        ("1e3", '"1e3"'),
        ("yes", '"yes"'),
        ("True", '"True"'),
        ("null", '"null"'),
        ("~", '"~"'),
        ("a b", '"a b"'),
        ("x:=y", '"x:=y"'),
        ('say "hi"', '"say \\"hi\\""'),
        ("it's", '"it\'s"'),
        ("a\\d+", '"a\\\\d+"'),
        ("two\nlines\t", '"two\\nlines\\t"'),
        ("\x7f\u2028", '"\\x7f\\L"'),
        ("µm °C", '"µm °C"'),
        ([1.0, 2.0], "[1.0, 2.0]"),
        ([1, 2.5], "[1.0, 2.5]"),
        ([1, 2], "[1, 2]"),
        ([True, False], "[true, false]"),
        (["a", "b c"], '[a, "b c"]'),
        ([""], '[""]'),
        (("/a", "/b"), "[/a, /b]"),
    ],
)
def test_parameter_value_text(value: object, text: str) -> None:
    assert format_parameter_value(value) == text


@pytest.mark.parametrize(("value", "error", "message"), [
    ([], ValueError, "an empty list has no ROS type"),
    ([1, "a"], ValueError, "a ROS array holds one type, this list mixes int, str"),
    ([True, 1], ValueError, "mixes bool, int"),
    (None, TypeError, r"None \(NoneType\) is not a bool, int, float or str"),
    ({"a": 1}, TypeError, "is not a bool, int, float or str"),
    ([[1]], TypeError, r"\[1\] \(list\) is not a bool"),
])
def test_a_value_without_ros_type_is_refused_naming_it(value: object, error: type, message: str) -> None:
    with pytest.raises(error, match=message):
        format_parameter_value(value)
    with pytest.raises(error, match=rf"^parameter 'gains': .*{message}"):
        param_arg("gains", value)


def test_list_kind_widens_ints_among_floats_only() -> None:
    assert list_kind([1, 2.0]) is float and list_kind([1, 2]) is int and list_kind(["a"]) is str


def test_the_argv_pieces() -> None:
    assert param_arg("rate", 5.0) == ["-p", "rate:=5.0"]
    assert param_args({"a": 1, "b": "x y"}) == ["-p", "a:=1", "-p", 'b:="x y"']
    assert ros_args({"loop": True}) == ["--ros-args", "-p", "loop:=true"]
    assert ros_args({}) == ["--ros-args"]
    assert remap_arg("__node", "plc") == ["-r", "__node:=plc"]


# (value, the type rcl must give it, the value it must read back)
ROUND_TRIP = [
    (True, "BOOL", True),
    (5000, "INTEGER", 5000),
    (-3, "INTEGER", -3),
    (5000.0, "DOUBLE", 5000.0),
    (1e20, "DOUBLE", 1e20),
    (2.5e-7, "DOUBLE", 2.5e-7),
    (-0.5, "DOUBLE", -0.5),
    ("5", "STRING", "5"),
    ("0417", "STRING", "0417"),
    ("1.5", "STRING", "1.5"),
    ("1e3", "STRING", "1e3"),
    ("yes", "STRING", "yes"),
    ("off", "STRING", "off"),
    ("True", "STRING", "True"),
    ("null", "STRING", "null"),
    ("~", "STRING", "~"),
    ("nan", "STRING", "nan"),
    ("inf", "STRING", "inf"),
    ("", "STRING", ""),
    ("a b", "STRING", "a b"),
    ("x:=y", "STRING", "x:=y"),
    ('say "hi"', "STRING", 'say "hi"'),
    ("it's", "STRING", "it's"),
    ("a\\d+$", "STRING", "a\\d+$"),
    ("^/rig/", "STRING", "^/rig/"),
    ("runs/{stamp}", "STRING", "runs/{stamp}"),
    ("/data/b ag's", "STRING", "/data/b ag's"),
    ("two\nlines\t", "STRING", "two\nlines\t"),
    ("µm °C", "STRING", "µm °C"),
    ("rig=A", "STRING", "rig=A"),
    ([1, 2.5], "DOUBLE_ARRAY", [1.0, 2.5]),
    ([1, 2], "INTEGER_ARRAY", [1, 2]),
    ([True, False], "BOOL_ARRAY", [True, False]),
    (["a", "1", "", "b c", "/a:=/x"], "STRING_ARRAY", ["a", "1", "", "b c", "/a:=/x"]),
    ([""], "STRING_ARRAY", [""]),
]


@pytest.mark.ros   # rcl_reads starts a node (discovery off)
def test_rcl_reads_every_value_back_with_its_type() -> None:
    """rcl's own parser, in a node process started with the arguments."""
    params = {f"p{i}": value for i, (value, _, _) in enumerate(ROUND_TRIP)}
    seen = rcl_reads(list(params), ros_args(params))
    assert seen == {f"p{i}": [kind, back] for i, (_, kind, back) in enumerate(ROUND_TRIP)}


@pytest.mark.ros   # rcl_reads starts a node (discovery off)
def test_rcl_reads_inf_and_nan_as_doubles() -> None:
    seen = rcl_reads(["a", "b", "c"], ros_args({"a": math.inf, "b": -math.inf, "c": math.nan}))
    assert seen["a"] == ["DOUBLE", math.inf] and seen["b"] == ["DOUBLE", -math.inf]
    assert seen["c"][0] == "DOUBLE" and math.isnan(seen["c"][1])
