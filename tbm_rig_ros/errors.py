"""The project's one error root: every package's base error is a :class:`RigError`.

A leaf (it imports nothing of the project), so every package may import it. The command line
(:mod:`tbm_rig_ros.cli`) catches ``RigError`` once, around the verb, prints one line and exits
with the error's :attr:`RigError.exit_code`:

==== ===========================================================================
code meaning
==== ===========================================================================
0    success
1    failure: the run could not be completed (a graph or node that died, a solver that
     failed, the middleware, the OS)
2    usage or bad input: an option, a parameter out of range, a file (bag, program,
     graph, profile) that is missing, malformed or does not match what it claims
130  interrupted (Ctrl-C / SIGINT)
==== ===========================================================================

Each package's base error sets ``exit_code`` honestly for what it stands for; a subclass of
another kind overrides it (e.g. ``launch.GraphError``, a bad graph: 2, under ``LaunchError``: 1).
The bases keep their ``ValueError`` / ``RuntimeError`` parents for callers that catch those.
"""

from __future__ import annotations

__all__ = ["EXIT_FAILURE", "EXIT_INTERRUPTED", "EXIT_OK", "EXIT_USAGE", "RigError"]

EXIT_OK = 0
EXIT_FAILURE = 1
EXIT_USAGE = 2
EXIT_INTERRUPTED = 130


class RigError(Exception):
    """Anything the project refuses or cannot do, with the exit status the command line gives it:
    ``EXIT_USAGE`` (2) for bad input, ``EXIT_FAILURE`` (1) otherwise."""

    exit_code: int = EXIT_FAILURE
