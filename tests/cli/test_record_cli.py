"""`tbm-rig record` option handling (no ROS graph): the recorder node's parameters, as rcl reads them."""

from __future__ import annotations

import argparse

import pytest
from rcl_params import rcl_reads

from tbm_rig_ros.cli import record as cli_record


def ros_arguments(*argv: str) -> list[str]:
    parser = argparse.ArgumentParser()
    cli_record.add_arguments(parser)
    return cli_record.ros_arguments(parser.parse_args(list(argv)))


def test_cli_maps_options_to_node_parameters():
    ros = ros_arguments("-o", "out/b", "/a", "/b", "--regex", "^/rig/", "--exclude", "x",
                        "--compression", "zstd", "--custom-data", "rig=A", "-d", "2")
    assert ros[0] == "--ros-args" and ros[1::2] == ["-p"] * (len(ros) // 2)
    pairs = dict(arg.split(":=", 1) for arg in ros[2::2])
    assert pairs == {"output": "out/b", "topics": "[/a, /b]", "all_topics": "false", "regex": '"^/rig/"',
                     "qos_overrides_path": '""', "max_bag_size_bytes": "0", "max_bag_duration_sec": "2.0",
                     "compression": "zstd", "custom_data": '["rig=A"]', "flush_period_sec": "0.25",
                     "exclude_regex": "x"}


@pytest.mark.ros   # rcl_reads starts a node (discovery off)
def test_the_recorder_node_reads_every_option_with_its_type():
    ros = ros_arguments("-o", "runs/{stamp} it's", "--all", "--exclude", "^/(rosout|x)$", "-b", "1000",
                        "--custom-data", "rig=A", "note=5", "--flush-period", "1")
    names = ["output", "topics", "all_topics", "regex", "qos_overrides_path", "max_bag_size_bytes",
             "max_bag_duration_sec", "compression", "custom_data", "flush_period_sec", "exclude_regex"]
    assert rcl_reads(names, ros) == {
        "output": ["STRING", "runs/{stamp} it's"], "topics": ["STRING_ARRAY", [""]],
        "all_topics": ["BOOL", True], "regex": ["STRING", ""], "qos_overrides_path": ["STRING", ""],
        "max_bag_size_bytes": ["INTEGER", 1000], "max_bag_duration_sec": ["DOUBLE", 0.0],
        "compression": ["STRING", "none"], "custom_data": ["STRING_ARRAY", ["rig=A", "note=5"]],
        "flush_period_sec": ["DOUBLE", 1.0], "exclude_regex": ["STRING", "^/(rosout|x)$"]}


def test_no_exclude_option_leaves_the_nodes_default():
    assert not any(arg.startswith("exclude_regex") for arg in ros_arguments("-o", "b", "--all"))


@pytest.mark.parametrize("pair", ["nokey", "=v"])
def test_a_custom_data_entry_without_a_key_is_refused(pair):
    with pytest.raises(ValueError, match=f"--custom-data {pair!r} is not KEY=VALUE"):
        ros_arguments("-o", "b", "--custom-data", pair)
