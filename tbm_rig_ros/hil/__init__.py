"""Hardware-in-the-loop preparation, pure (no ROS): judging a device against the topic contract,
and what a rehearsed fault does to a sensor's output.

| module         | responsibility                                                              |
|----------------|-----------------------------------------------------------------------------|
| `observations` | what the live watcher records per message and per publisher                  |
| `expectations` | what the contract asks of the device in a node's place (`Expectation`, `graph_role`) |
| `rules`        | one function per rule, `(Expectation, Observations) -> Verdict`; `judge`      |
| `report`       | the verdicts as lines, JSON and an exit code (`tbm-rig hil check`)           |
| `faults`       | a fault's effect on a block or a reading (`apply_to_block`), the start/end events |
| `errors`       | `HilInputError`                                                              |

The ROS side calls these: the live watcher (`nodes.hil_watch`), the nodes' fault injection
(`nodes.fault_injection`) and the command (`cli.hil`).
Submodules import each other directly, never this `__init__`.
"""
