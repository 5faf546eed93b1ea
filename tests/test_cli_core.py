import json
import subprocess
import sys

import pytest

from fdlab.cli import main


def run_cli(*args):
    proc = subprocess.run(
        [sys.executable, "-m", "fdlab", *args], capture_output=True, text=True, timeout=120
    )
    return proc.returncode, proc.stdout, proc.stderr


def test_simulate_json_contract():
    rc, out, err = run_cli("simulate", "--current", "20", "--square", "10000", "10", "--json")
    assert rc == 0, err
    data = json.loads(out)
    assert data["failure_time_h"] == pytest.approx(96.7, rel=0.01)
    assert data["final_dbar"] == pytest.approx(0.99)
    assert data["params"]["J2"] == 0.2 and data["params"]["m"] == 0.01
    assert {"nfev", "n_segments", "method"} <= set(data["solver"])


def test_simulate_no_failure_is_null(capsys):
    assert main(["simulate", "--t-end-h", "10", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["failure_time_h"] is None and 0 < data["final_dbar"] < 0.1


def test_set_changes_the_life(capsys):
    assert main(["simulate", "--set", "m=0.02", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["params"]["d_max"] == pytest.approx(500.0)


@pytest.mark.parametrize(
    "args, word",
    [
        (["--current", "-1"], "--current"),
        (["--current", "nan"], "--current"),
        (["--set", "J3=1"], "valid names"),
        (["--set", "J1=-1"], "J1"),
        (["--set", "J1"], "NAME=VALUE"),
        (["--square", "0", "10"], "--square"),
        (["--threshold", "1.5"], "threshold"),
        (["--threshold", "0"], "threshold"),
        (["--t-end-h", "-3"], "--t-end-h"),
    ],
)
def test_bad_input_is_one_line_and_exit_2(args, word, capsys):
    assert main(["simulate", *args]) == 2
    err = capsys.readouterr().err.strip()
    assert word in err and "\n" not in err and "Traceback" not in err


def test_help_and_simulate_do_not_import_matplotlib():
    code = (
        "import sys, contextlib, io\n"
        "from fdlab.cli import main\n"
        "with contextlib.redirect_stdout(io.StringIO()):\n"
        "    main(['simulate', '--t-end-h', '1', '--json'])\n"
        "print(sorted(m for m in ('matplotlib', 'jupyter', 'IPython') if m in sys.modules))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


def test_help_lists_commands():
    rc, out, _ = run_cli("--help")
    assert rc == 0 and "simulate" in out and "reproduce" in out


def test_reproduce_into_an_unwritable_folder_is_one_line_and_exit_2(tmp_path):
    """Checked before the minutes of computing; works as root too (the parent is a file)."""
    blocker = tmp_path / "a-file"
    blocker.write_text("not a folder")
    rc, out, err = run_cli("reproduce", "--out", str(blocker / "results"), "--quick", "--no-mc")
    assert rc == 2 and out == ""
    assert err.count("\n") == 1 and "--out" in err and "Traceback" not in err


def test_only_input_errors_are_one_line(monkeypatch, capsys):
    """Validation (InputError) is exit 2 in one line; a ValueError from inside numpy is a bug."""
    import numpy as np

    import fdlab.commands.simulate as command
    from fdlab.params import InputError

    def bad_input(_args):
        raise InputError("--current must be finite")

    def internal_bug(_args):
        return np.broadcast_shapes((3,), (2,))  # a shape mismatch: raised inside numpy

    monkeypatch.setattr(command, "run", bad_input)
    assert main(["simulate"]) == 2
    assert capsys.readouterr().err == "fdlab simulate: error: --current must be finite\n"
    monkeypatch.setattr(command, "run", internal_bug)
    with pytest.raises(ValueError, match="shape"):
        main(["simulate"])


def test_a_command_module_that_fails_to_import_is_not_skipped(monkeypatch):
    import fdlab.cli as cli

    monkeypatch.setitem(cli.COMMANDS, "ghost", "fdlab.commands.no_such_command")
    with pytest.raises(ModuleNotFoundError, match="no_such_command"):
        cli.build_parser()
