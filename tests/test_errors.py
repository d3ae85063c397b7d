"""One error root and one set of exit codes (`tbm_rig_ros/errors.py`, docs/architecture.md "Errors and
exit codes"): every package's base error is a `RigError` whose `exit_code` is the documented one, and
every verb of `tbm-rig`, through `cli.main` and through its own module's `main`, turns a bad bag, a
usage error and a failure into 2, 2 and 1 with one line on stderr; Ctrl-C into 130. No ROS."""

from __future__ import annotations

import ast
import importlib
import re
from pathlib import Path

import pytest

from tbm_rig_ros import cli
from tbm_rig_ros.bag import BagError
from tbm_rig_ros.cli import _common, bag, bridge, calibrate, fit, play, record
from tbm_rig_ros.cli._common import UsageError, profile_choices
from tbm_rig_ros.errors import EXIT_FAILURE, EXIT_INTERRUPTED, EXIT_USAGE, RigError
from tbm_rig_ros.experiment.errors import ExperimentError
from tbm_rig_ros.model.profiles import Profile

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "tbm_rig_ros"
ERROR_MODULES = sorted(p.parent.name for p in PACKAGE.glob("*/errors.py"))

# The documented kind of every base error and of the subclasses that are of another kind.
EXPECTED_CODES = {
    "tbm_rig_ros.bag.errors.BagError": EXIT_USAGE,
    "tbm_rig_ros.model.errors.ModelInputError": EXIT_USAGE,
    "tbm_rig_ros.sensors.errors.SensorConfigError": EXIT_USAGE,
    "tbm_rig_ros.transport.errors.TransportError": EXIT_USAGE,
    "tbm_rig_ros.transport.errors.SelectionError": EXIT_USAGE,
    "tbm_rig_ros.transport.errors.PlayError": EXIT_USAGE,
    "tbm_rig_ros.analysis.errors.AnalysisError": EXIT_USAGE,
    "tbm_rig_ros.paper.errors.PaperError": EXIT_FAILURE,
    "tbm_rig_ros.launch.errors.LaunchError": EXIT_FAILURE,
    "tbm_rig_ros.launch.errors.GraphError": EXIT_USAGE,
    "tbm_rig_ros.launch.errors.NodeStartError": EXIT_FAILURE,
    "tbm_rig_ros.experiment.errors.ExperimentError": EXIT_FAILURE,
    "tbm_rig_ros.experiment.errors.ConductorError": EXIT_FAILURE,
    "tbm_rig_ros.nodes.errors.NodeError": EXIT_FAILURE,
    "tbm_rig_ros.cli._common.UsageError": EXIT_USAGE,
    "tbm_rig_ros.plc.errors.PlcInputError": EXIT_USAGE,
    "tbm_rig_ros.hil.errors.HilInputError": EXIT_USAGE,
    "tbm_rig_ros.bag.writer.PartialWrite": EXIT_FAILURE,
    "tbm_rig_ros.analysis.replay_pipeline.PipelineError": EXIT_FAILURE,
}

# The parents callers catch (`except ValueError` / `except RuntimeError`) kept under the root.
KEPT_PARENTS = {
    "tbm_rig_ros.model.errors.ModelInputError": ValueError,
    "tbm_rig_ros.sensors.errors.SensorConfigError": ValueError,
    "tbm_rig_ros.transport.errors.TransportError": ValueError,
    "tbm_rig_ros.analysis.errors.AnalysisError": ValueError,
    "tbm_rig_ros.launch.errors.LaunchError": RuntimeError,
    "tbm_rig_ros.launch.errors.GraphError": ValueError,
    "tbm_rig_ros.experiment.errors.ExperimentError": RuntimeError,
    "tbm_rig_ros.nodes.errors.NodeError": RuntimeError,
    "tbm_rig_ros.cli._common.UsageError": ValueError,
    "tbm_rig_ros.plc.errors.PlcInputError": ValueError,
    "tbm_rig_ros.hil.errors.HilInputError": ValueError,
    "tbm_rig_ros.analysis.replay_pipeline.PipelineError": RuntimeError,
}


def _class(dotted: str) -> type:
    module, _, name = dotted.rpartition(".")
    return getattr(importlib.import_module(module), name)


def _errors_defined_in(package: str) -> list[type]:
    module = importlib.import_module(f"tbm_rig_ros.{package}.errors")
    return [value for value in vars(module).values()
            if isinstance(value, type) and issubclass(value, BaseException) and value.__module__ == module.__name__]


# ---------------------------------------------------------------------------------------------------
# The tree.

def test_the_root_is_a_leaf_that_imports_nothing_of_the_project():
    tree = ast.parse((PACKAGE / "errors.py").read_text(encoding="utf-8"))
    imported = [n.module or "" for n in ast.walk(tree) if isinstance(n, ast.ImportFrom)]
    imported += [a.name for n in ast.walk(tree) if isinstance(n, ast.Import) for a in n.names]
    assert [name for name in imported if name.startswith("tbm_rig_ros")] == []
    assert RigError.__bases__ == (Exception,) and RigError.exit_code == EXIT_FAILURE


@pytest.mark.parametrize("package", ERROR_MODULES)
def test_every_error_of_every_package_is_a_rig_error(package):
    errors = _errors_defined_in(package)
    assert errors, f"tbm_rig_ros/{package}/errors.py defines no error"
    assert [e.__name__ for e in errors if not issubclass(e, RigError)] == []


def test_every_package_with_errors_is_known():
    assert {"analysis", "bag", "experiment", "hil", "launch", "model", "nodes", "paper", "plc", "sensors",
            "transport"} == set(ERROR_MODULES)


@pytest.mark.parametrize("dotted, code", sorted(EXPECTED_CODES.items()))
def test_each_error_has_its_documented_exit_code(dotted, code):
    error = _class(dotted)
    assert issubclass(error, RigError) and error.exit_code == code


@pytest.mark.parametrize("dotted, parent", sorted(KEPT_PARENTS.items(), key=lambda item: item[0]))
def test_the_bases_keep_the_parent_callers_catch(dotted, parent):
    assert issubclass(_class(dotted), parent)


def test_the_docs_table_is_the_codes_of_the_code():
    text = (ROOT / "docs" / "architecture.md").read_text(encoding="utf-8")
    section = text.split("### Errors and exit codes", 1)[1].split("\n## ", 1)[0]
    rows = re.findall(r"^\| `(\w+)` \([^|]*\) \| [^|]* \| (\d+)", section, re.MULTILINE)
    documented = {name: int(code) for name, code in rows}
    in_code = {dotted.rpartition(".")[2]: code for dotted, code in EXPECTED_CODES.items()}
    assert documented == {
        name: code for name, code in in_code.items() if name in documented}
    bases = {"BagError", "ModelInputError", "SensorConfigError", "TransportError", "AnalysisError", "PaperError",
             "LaunchError", "GraphError", "ExperimentError", "NodeError", "UsageError", "PlcInputError"}
    assert bases <= set(documented)
    assert re.findall(r"^\| (\d+) \|", section, re.MULTILINE) == ["0", "1", "2", "130"]


# ---------------------------------------------------------------------------------------------------
# The command line: one catch, the same codes for every verb.

# Each verb through cli.main: the arguments that parse, and the module function its parser dispatches to.
VERBS = {
    "up": (["up"], "tbm_rig_ros.cli.up", "run"),
    "experiment": (["experiment"], "tbm_rig_ros.cli.experiment", "run"),
    "analyse": (["analyse", "some.bag"], "tbm_rig_ros.cli.analyse", "run"),
    "calibrate": (["calibrate", "thermal", "some.bag", "--out", "p.yaml"], "tbm_rig_ros.cli.calibrate",
                  "run_thermal"),
    "model": (["model"], "tbm_rig_ros.cli.model", "run"),
    "dynamics": (["dynamics"], "tbm_rig_ros.cli.dynamics", "run"),
    "fit": (["fit", "30H7/p6"], "tbm_rig_ros.cli.fit", "run"),
    "bag": (["bag", "info", "some.bag"], "tbm_rig_ros.cli.bag", "_cmd_info"),
    "play": (["play", "some.bag"], "tbm_rig_ros.cli.play", "run"),
    "record": (["record", "-o", "out"], "tbm_rig_ros.cli.record", "run"),
    "bridge": (["bridge"], "tbm_rig_ros.cli.bridge", "run"),
    "hil": (["hil", "check", "dh5980_x"], "tbm_rig_ros.cli.hil", "run"),
}

ERRORS = [
    pytest.param(BagError("bag some.bag: truncated chunk"), EXIT_USAGE, id="bad-bag"),
    pytest.param(UsageError("--only and --without exclude each other"), EXIT_USAGE, id="usage"),
    pytest.param(FileNotFoundError(2, "No such file or directory", "nowhere.yaml"), EXIT_USAGE, id="missing-file"),
    pytest.param(ExperimentError("required node 'plc' died"), EXIT_FAILURE, id="failure"),
    pytest.param(PermissionError(13, "Permission denied", "runs/x"), EXIT_FAILURE, id="os-failure"),
]


def _raising(error: BaseException):
    def verb(*_args, **_kwargs) -> int:
        raise error
    return verb


def test_the_table_names_every_verb():
    assert set(VERBS) == set(cli.VERBS)


@pytest.mark.parametrize("error, code", ERRORS)
@pytest.mark.parametrize("verb", sorted(VERBS))
def test_every_verb_maps_an_error_to_its_code_in_one_line(verb, error, code, monkeypatch, capsys):
    argv, module, function = VERBS[verb]
    monkeypatch.setattr(importlib.import_module(module), function, _raising(error))
    assert cli.main(argv) == code
    captured = capsys.readouterr()
    assert captured.err == f"tbm-rig {verb}: {_common.one_line(error)}\n" and "Traceback" not in captured.err


@pytest.mark.parametrize("verb", sorted(VERBS))
def test_every_verb_exits_130_on_ctrl_c(verb, monkeypatch, capsys):
    argv, module, function = VERBS[verb]
    monkeypatch.setattr(importlib.import_module(module), function, _raising(KeyboardInterrupt()))
    assert cli.main(argv) == EXIT_INTERRUPTED
    assert capsys.readouterr().err == "tbm-rig: interrupted\n"


def test_a_bug_keeps_its_traceback(monkeypatch):
    monkeypatch.setattr(fit, "run", _raising(ZeroDivisionError("a bug")))
    with pytest.raises(ZeroDivisionError):
        cli.main(["fit", "30H7/p6"])


def test_a_plc_input_error_is_bad_input(monkeypatch, capsys):
    from tbm_rig_ros.plc import PlcInputError
    monkeypatch.setattr(fit, "run", _raising(PlcInputError("speed_rpm must be in [0, 60], got 99")))
    assert cli.main(["fit", "30H7/p6"]) == EXIT_USAGE
    assert capsys.readouterr().err == "tbm-rig fit: speed_rpm must be in [0, 60], got 99\n"


# Each verb module's own main (python -m tbm_rig_ros.cli.VERB): the same catch, the same codes.
STANDALONE = {
    "fit": (fit, ["30H7/p6"], "run"),
    "play": (play, ["some.bag"], "run"),
    "bag": (bag, ["info", "some.bag"], "_cmd_info"),
    "calibrate": (calibrate, ["thermal", "some.bag", "--out", "p.yaml"], "run_thermal"),
    "record": (record, ["-o", "out"], "run"),
    "bridge": (bridge, [], "run"),
}


@pytest.mark.parametrize("error, code", ERRORS)
@pytest.mark.parametrize("verb", sorted(STANDALONE))
def test_every_module_main_maps_an_error_to_the_same_code(verb, error, code, monkeypatch, capsys):
    module, argv, function = STANDALONE[verb]
    monkeypatch.setattr(module, function, _raising(error))
    assert module.main(argv) == code
    assert capsys.readouterr().err == f"tbm-rig {verb}: {_common.one_line(error)}\n"


# Real refusals, not stand-ins: each verb's own bad input exits 2.
@pytest.mark.parametrize("argv, message", [
    (["fit", "30Q7/p6"], "tbm-rig fit: "),
    (["bag", "info", "{missing}"], "tbm-rig bag: "),
    (["play", "{missing}"], "tbm-rig play: bag "),
    (["analyse", "{missing}"], "tbm-rig analyse: cannot read bag"),
    (["dynamics", "--seeds", "1"], "tbm-rig dynamics: --seeds 1 refused"),
    (["record", "-o", "out", "--custom-data", "novalue"], "tbm-rig record: --custom-data 'novalue' is not KEY=VALUE"),
    (["bridge", "--host", "a b"], "tbm-rig bridge: host='a b' refused"),
])
def test_real_bad_input_exits_2_in_one_line(argv, message, tmp_path, capsys):
    argv = [a.replace("{missing}", str(tmp_path / "nowhere")) for a in argv]
    assert cli.main(argv) == EXIT_USAGE
    err = capsys.readouterr().err
    assert err.startswith(message) and err.count("\n") == 1, err


# ---------------------------------------------------------------------------------------------------
# --profile: its choices are the profile type's.

def _subparser(parser, *names):
    for name in names:
        action = next(a for a in parser._actions if a.__class__.__name__ == "_SubParsersAction")
        parser = action.choices[name]
    return parser


@pytest.mark.parametrize("verb, option", [(("experiment",), "--profile"), (("model",), "--profile"),
                                          (("dynamics",), "--profile"), (("calibrate", "thermal"), "--base")])
def test_the_profile_choices_come_from_the_profile_type(verb, option):
    parser = _subparser(cli._parser(), *verb)
    action = next(a for a in parser._actions if option in a.option_strings)
    assert list(action.choices) == [p.value for p in Profile] == profile_choices()
    assert action.default in action.choices
