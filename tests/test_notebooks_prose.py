"""Numbers in the notebooks' prose are computed: fdlab.prose and the check cells that use it.

Beside each reading that quotes computed figures sits a cell, tagged ``remove-cell`` (the docs
site hides it), that calls ``check_quoted((value, "as written"), ...)``. Here: the helper rounds
at the written precision and fails when it should; every number a check cell names is written
in the reading just above it; and a changed model constant makes a notebook fail.
"""

from __future__ import annotations

import ast
import re
from decimal import Decimal
from pathlib import Path

import jupytext
import nbformat
import pytest

from fdlab.prose import check_quoted, format_as_written, parse_written

NOTEBOOKS = Path(__file__).resolve().parent.parent / "notebooks"
SOURCES = sorted(NOTEBOOKS.glob("*.md"))
LESSONS = [p for p in SOURCES if not p.stem.startswith("00-")]


# -- the helper ------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("written", "expected"),
    [
        ("300.003", Decimal("300.003")),
        ("0.50", Decimal("0.50")),
        ("\u22120.05", Decimal("-0.05")),
        ("+0.05", Decimal("0.05")),
        ("69", Decimal("69")),
        ("550", Decimal("5.5E+2")),
        ("10 000", Decimal("1E+4")),
        ("10\\,000", Decimal("1E+4")),
        ("2.1e-4", Decimal("2.1E-4")),
        ("2.2\\cdot10^6", Decimal("2.2E+6")),
        ("2.2\\cdot10^{6}", Decimal("2.2E+6")),
        ("3·10^7", Decimal("3E+7")),
        ("10^{-5}", Decimal("1E-5")),
        ("+1.818·10⁻⁶", Decimal("1.818E-6")),
        ("\u22124.34·10⁻⁵", Decimal("-4.34E-5")),
        ("0", Decimal("0")),
    ],
)
def test_written_numbers_parse_with_their_precision(written: str, expected: Decimal) -> None:
    got = parse_written(written)
    assert got == expected and got.as_tuple().exponent == expected.as_tuple().exponent


@pytest.mark.parametrize("bad", ["", "about 3", "3 h", "1.2.3", "e5", "10^", "nan", "inf"])
def test_malformed_written_numbers_are_refused(bad: str) -> None:
    with pytest.raises(ValueError, match="written must be"):
        parse_written(bad)


def test_values_agree_at_the_written_precision_only() -> None:
    check_quoted(
        (300.0034, "300.003"),
        (-0.0451, "\u22120.05"),
        (546.0, "550"),
        (69, "69"),
        (2.16e6, "2.2\\cdot10^6"),
        (0.5049, "0.50"),
    )
    for value, written in [
        (300.0036, "300.003"),
        (0.34, "\u22120.05"),
        (544.9, "550"),
        (70, "69"),
        (2.26e6, "2.2e6"),
        (0.5051, "0.50"),
        (-0.05, "0.05"),
    ]:
        with pytest.raises(AssertionError, match=re.escape(f"the text says {written}")):
            check_quoted((value, written))


def test_a_mismatch_names_every_wrong_number_and_what_to_write() -> None:
    with pytest.raises(AssertionError) as err:
        check_quoted((96.505, "96.505"), (-0.0512, "0.34"), (2.54e-4, "2.1e-4"))
    msg = str(err.value)
    assert "96.505" not in msg
    assert "the text says 0.34" in msg and "write -0.05" in msg
    assert "the text says 2.1e-4" in msg and "write 0.00025" in msg


def test_rounding_is_half_even_on_the_shortest_decimal() -> None:
    assert format_as_written(0.125, "0.00") == "0.12"
    assert format_as_written(0.135, "0.00") == "0.14"
    assert format_as_written(2.675, "0.00") == "2.68"  # 2.675 is printed 2.675, not 2.67499...


@pytest.mark.parametrize(
    "pair", [(float("nan"), "1"), (float("inf"), "1"), ("3", "3"), (3.0, 3.0), (3.0,)]
)
def test_malformed_pairs_are_refused(pair: tuple) -> None:
    with pytest.raises(ValueError):
        check_quoted(pair)


# -- the notebooks' check cells --------------------------------------------------------------


def _check_cells(source: Path) -> list[tuple[int, nbformat.NotebookNode, list[str]]]:
    """(index, cell, written numbers) of every cell that calls check_quoted."""
    found = []
    for k, cell in enumerate(jupytext.read(source).cells):
        if cell.cell_type != "code" or "check_quoted(" not in cell.source:
            continue
        written = []
        for node in ast.walk(ast.parse(cell.source)):
            if isinstance(node, ast.Call) and getattr(node.func, "id", None) == "check_quoted":
                for arg in node.args:
                    assert isinstance(arg, ast.Tuple) and len(arg.elts) == 2, (
                        f"{source.name} cell {k}: check_quoted takes (value, 'written') pairs"
                    )
                    lit = arg.elts[1]
                    assert isinstance(lit, ast.Constant) and isinstance(lit.value, str), (
                        f"{source.name} cell {k}: the written number must be a string literal"
                    )
                    written.append(lit.value)
        found.append((k, cell, written))
    return found


def _written_in(number: str, text: str) -> bool:
    return re.search(rf"(?<![\d.]){re.escape(number)}(?!\d|\.\d)", text) is not None


@pytest.mark.parametrize("source", LESSONS, ids=[p.stem for p in LESSONS])
def test_each_check_cell_checks_numbers_of_the_reading_above_it(source: Path) -> None:
    cells = jupytext.read(source).cells
    checks = _check_cells(source)
    assert checks, f"{source.name}: no check_quoted cell; its readings' numbers are unchecked"
    for k, cell, written in checks:
        assert "remove-cell" in cell.metadata.get("tags", []), (
            f"{source.name} cell {k}: tag the check cell `remove-cell` (hidden on the site)"
        )
        assert written, f"{source.name} cell {k}: check_quoted with no number"
        above = next(c.source for c in reversed(cells[:k]) if c.cell_type == "markdown")
        absent = [w for w in written if not _written_in(w, above)]
        assert not absent, (
            f"{source.name} cell {k}: {absent} not written in the Markdown cell above it"
        )


def test_written_number_matching_is_token_wise() -> None:
    text = r"fails at **300.003 h**, $2.2\cdot10^6$ s, 0.57 m/s, 61 % and −0.05 %."
    for present in ("300.003", r"2.2\cdot10^6", "0.57", "61", "0.05"):
        assert _written_in(present, text), present
    for absent in ("300.0", "0.5", "1", "2.", "7"):
        assert not _written_in(absent, text), absent


@pytest.mark.slow
def test_a_changed_model_constant_makes_the_notebook_fail() -> None:
    """Notebook 01 with the motor's damping B1 raised by 10 %: the right-hand side's check fails."""
    from nbclient import NotebookClient
    from nbclient.exceptions import CellExecutionError

    source = NOTEBOOKS / "01-model-and-sharp-stage.md"
    rhs_check = next(k for k, cell, _ in _check_cells(source) if "model.rhs" in cell.source)
    imports = "PAPER = fd.PAPER"
    perturbed = "from dataclasses import replace\nPAPER = replace(fd.PAPER, B1=1.1 * fd.PAPER.B1)"

    def run(substitute: str) -> None:
        nb = jupytext.read(source)
        nb.cells = nb.cells[: rhs_check + 1]
        (cell,) = [c for c in nb.cells if imports in c.source]
        cell.source = cell.source.replace(imports, substitute)
        NotebookClient(
            nb, timeout=120, kernel_name="python3", resources={"metadata": {"path": NOTEBOOKS}}
        ).execute()

    run(imports)  # as written, the prefix passes its checks
    with pytest.raises(CellExecutionError, match="the text says -352, the computation gives"):
        run(perturbed)
