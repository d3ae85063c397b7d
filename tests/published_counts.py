"""The equality every recorded run must hold (`transport.published_check`), as a test assertion."""

from __future__ import annotations

from pathlib import Path

from tbm_rig_ros.transport.published_check import check_published, logged_counts


def assert_everything_published_is_recorded(bag: Path, output: str, topics=None) -> dict[str, int]:
    """Each topic's messages in the bag = what its publishers logged; the logged counts."""
    problems = check_published(bag, output, topics)
    assert not problems, "\n".join(problems) + "\n" + output[-3000:]
    return logged_counts(output)
