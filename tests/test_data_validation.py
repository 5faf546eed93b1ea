"""Bad drive logs: one-line errors naming the row and the column, exit code 2 from the CLI."""

from __future__ import annotations

import numpy as np
import pytest

from fdlab.cli import main
from fdlab.data.io import parquet_available, read_log, write_log
from fdlab.data.schema import DriveLog, LogError

HEAD = "t_s,current_A,omega_motor_rad_s,omega_wheel_rad_s\n"
GOOD = "0,20,0.1,0.0\n0.001,20,2.9,0.01\n0.002,20,5.1,0.02\n"

# kind -> (file content, text the one-line message must contain)
BAD_CSV = {
    "non-finite value": (
        HEAD + GOOD + "0.003,20,nan,0.03\n",
        "row 4 (line 5), column omega_motor_rad_s",
    ),
    "infinite value": (HEAD + GOOD + "0.003,inf,7,0.03\n", "row 4 (line 5), column current_A"),
    "time not increasing": (HEAD + GOOD + "0.002,20,7,0.03\n", "row 4 (line 5), column t_s"),
    "time going back": (HEAD + "5,20,1,0\n4,20,1,0\n", "row 2 (line 3), column t_s"),
    "missing current column": ("t_s,omega_wheel_rad_s\n0,1\n", "column current_A: missing"),
    "missing time column": ("current_A,omega_wheel_rad_s\n0,1\n", "column t_s: missing"),
    "no speed column": ("t_s,current_A\n0,1\n", "missing; a log needs at least one of"),
    "unknown column": (HEAD.strip() + ",torque_Nm\n0,20,1,0,3\n", "column 'torque_Nm': unknown"),
    "duplicate column": ("t_s,current_A,t_s\n0,1,0\n", "column t_s: appears twice"),
    "negative current": (HEAD + GOOD + "0.003,-2,7,0.03\n", "row 4 (line 5), column current_A"),
    "empty file": ("", "empty file"),
    "only comments": ("# nothing here\n\n", "empty file"),
    "header without rows": (HEAD, "no data rows"),
    "truncated file": (HEAD + GOOD + "0.003,20,7", "row 4 (line 5): truncated"),
    "row with missing fields": (HEAD + "0,20,1\n" + GOOD, "row 1 (line 2): has 3 fields"),
    "not a number": (HEAD + "0,20,fast,0\n", "row 1 (line 2), column omega_motor_rad_s"),
    "not a log (other table)": ("time,value\n1,2\n", "not a drive log"),
    "not a log (no header)": ("0,20,1,0\n1,20,1,0\n", "not a drive log"),
    "not a log (JSON)": ('{"t_s": [0, 1]}\n', "not a drive log"),
}


@pytest.mark.parametrize("kind", list(BAD_CSV))
def test_bad_csv_is_one_line_error(tmp_path, kind):
    text, expected = BAD_CSV[kind]
    path = tmp_path / "log.csv"
    path.write_text(text)
    with pytest.raises(LogError) as info:
        read_log(path)
    msg = str(info.value)
    assert "\n" not in msg
    assert expected in msg
    assert str(path) in msg


@pytest.mark.parametrize(
    "kind",
    [
        "non-finite value",
        "truncated file",
        "not a log (no header)",
        "negative current",
        "empty file",
        "unknown column",
        "time not increasing",
    ],
)
@pytest.mark.parametrize(
    "command", [["fit"], ["estimate"], ["rul", "--current", "20", "--square", "100", "10"]]
)
def test_cli_rejects_bad_log_with_exit_2(tmp_path, capsys, kind, command):
    path = tmp_path / "log.csv"
    path.write_text(BAD_CSV[kind][0])
    rc = main([command[0], "--data", str(path), *command[1:]])
    err = capsys.readouterr().err.strip()
    assert rc == 2
    assert len(err.splitlines()) == 1
    assert err.startswith(f"fdlab {command[0]}: error: ")
    assert BAD_CSV[kind][1] in err


def test_binary_file_is_not_a_log(tmp_path):
    path = tmp_path / "photo.csv"
    path.write_bytes(b"\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR")
    with pytest.raises(LogError, match="not a drive log"):
        read_log(path)


def test_missing_file_and_directory(tmp_path):
    with pytest.raises(LogError, match="no such file"):
        read_log(tmp_path / "absent.csv")
    with pytest.raises(LogError, match="is a directory"):
        read_log(tmp_path)


@pytest.mark.skipif(not parquet_available(), reason="pyarrow is not installed (Parquet optional)")
def test_truncated_parquet(tmp_path):
    log = DriveLog(np.arange(5) * 1e-3, np.full(5, 20.0), np.arange(5.0), np.zeros(5))
    good = write_log(log, tmp_path / "log.parquet")
    bad = tmp_path / "cut.parquet"
    bad.write_bytes(good.read_bytes()[:60])
    with pytest.raises(LogError, match="not a readable Parquet log"):
        read_log(bad)


def test_parquet_without_pyarrow_is_a_clear_error(tmp_path, monkeypatch):
    import fdlab.data.io as dio

    monkeypatch.setattr(dio, "parquet_available", lambda: False)
    path = tmp_path / "log.parquet"
    path.write_bytes(b"PAR1")
    with pytest.raises(LogError, match="needs pyarrow"):
        read_log(path)


def test_drivelog_validates_arrays():
    t = np.array([0.0, 1.0, 2.0])
    with pytest.raises(LogError, match="row 3, column omega_wheel_rad_s"):
        DriveLog(t, np.ones(3), None, np.array([0.0, 1.0, np.inf]))
    with pytest.raises(LogError, match="column current_A: has 2 values"):
        DriveLog(t, np.ones(2), np.zeros(3))
    with pytest.raises(LogError, match="at least one of"):
        DriveLog(t, np.ones(3))
    with pytest.raises(LogError, match="no data rows"):
        DriveLog(np.zeros(0), np.zeros(0), np.zeros(0))
