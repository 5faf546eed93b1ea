"""Generate notebooks/00-index.ipynb: the index of the series and how to use it.

The table lists every notebook of the series; one that does not exist yet when the index
is built is marked "in preparation" (rebuild the index when it lands). Exercises are
linked by the names in the checker's registry (``fdlab.checker.registry``).
"""

# ruff: noqa: E501  (markdown cells: long lines of tables and links are fine)
from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from _common import INSTALL_CELL, NOTEBOOKS, code, md, write  # noqa: E402

NAME = "00-index"
EXERCISES = NOTEBOOKS.parent / "exercises"

# (notebook, title, what it teaches, prerequisites)
SERIES = [
    (
        "00-index",
        "Index and how to use the series",
        "this page: the map, how to run the notebooks, how to check the exercises",
        "—",
    ),
    (
        "01-model-and-sharp-stage",
        "The model and the sharp stage",
        "eqs. 1–18, Table 2 powers and the energy balance; a 20 A start-up: Figs. 5 (powers), 6 (contact loss, why its peak is largest near α ≈ 5.25), 7 (D over 5 s)",
        "ODEs, Newton's law for rotation",
    ),
    (
        "02-life-and-duty-cycle",
        "A whole life and the duty cycle",
        "Figs. 8–11: failure at ≈ 300 h under a step and ≈ 96.5 h under the square duty cycle; η near failure; why α never goes negative; the slow-manifold quadrature and a reduced duty-cycle model; two time scales and segment-wise implicit integration",
        "01",
    ),
    (
        "03-monte-carlo",
        "Monte Carlo",
        "Figs. 12–13: random m, b (internal) and random on/off times (external); reproducible seeds (serial, parallel or dask); fan plots, reliability R(t) with confidence bands, normality tests; delta-method and renewal–reward estimates; the reduced two-time-scale model for fleets",
        "02; basic probability",
    ),
    (
        "04-linear-analysis",
        "Linear analysis",
        "the drive as a python-control `nlsys`; operating points and linearisation along the wear path; two stable mechanical poles and one unstable wear pole; Bode plots; linear against nonlinear steps; observability Gramian and Cramér–Rao bound",
        "01, 02; state space and transfer functions",
    ),
    (
        "05-estimation",
        "State estimation",
        "filterpy EKF and UKF for α and D̄ from noisy 1 kHz encoders, with known and unknown wear law; the transition and its Jacobian; NEES/NIS consistency; beating the paper's eq. 24 estimator; where the information is in a 96-h life",
        "01, 02, 04; Kalman filtering basics",
    ),
    (
        "06-prognosis",
        "Prognosis",
        "the remaining useful life as a distribution (median, 90 % interval) under step, square or random usage; learning an unknown wear law on line; α-λ accuracy, prognostic horizon, relative accuracy",
        "02, 03, 05",
    ),
    (
        "07-reliability-adaptive-control",
        "Reliability-adaptive control",
        "a PI loop on the wheel's speed designed with python-control (margins, `step_info`); anti-windup; soft starts and coast-rate stops that multiply the life; closed-loop lives; a life-versus-distance Pareto front; the UKF's D̄ in the loop",
        "02, 04, 05; PI control",
    ),
    (
        "08-your-own-data",
        "Your own data",
        "a drive log in (validated row by row) and out (`fdlab simulate --log`); why speeds identify b and m·c but not m and c; fitting the wear law with Laplace uncertainties; an RTS-smoothed α/D̄ history; the RUL of that unit",
        "05, 06",
    ),
]

def exercises_by_notebook() -> dict[str, list[str]]:
    """Exercise names per notebook, from the checker's registry (the source of truth).

    Falls back to the folders present in ``exercises/`` whose name starts with the
    notebook's number when the checker is not installed.
    """
    try:
        from fdlab.checker.registry import EXERCISES as REGISTRY
    except ImportError:  # pragma: no cover - the checker is optional for the index
        REGISTRY = ()
    out: dict[str, list[str]] = {name: [] for name, *_ in SERIES}
    if REGISTRY:
        for ex in REGISTRY:
            out.setdefault(ex.notebook, []).append(ex.name)
        return out
    folders = sorted(p.name for p in EXERCISES.iterdir()) if EXERCISES.is_dir() else []
    for name in out:
        out[name] = [f for f in folders if f.startswith(name[:3])]
    return out


def series_table() -> str:
    by_notebook = exercises_by_notebook()
    rows = [
        "| # | notebook | what it teaches | prerequisites | exercises |",
        "|---|---|---|---|---|",
    ]
    for name, title, teaches, prereq in SERIES:
        num = name[:2]
        exists = (NOTEBOOKS / f"{name}.ipynb").is_file()
        link = f"[{title}]({name}.ipynb)" if exists else f"{title} *(in preparation)*"
        ex = by_notebook.get(name, [])
        ex_links = ", ".join(f"[`{e}`](../exercises/{e}/)" for e in ex) if ex else "—"
        rows.append(f"| {num} | {link} | {teaches} | {prereq} | {ex_links} |")
    return "\n".join(rows)


def cells() -> list:
    return [
        md(
            """
# fdlab — a course on the deterioration of a friction drive

*fdlab notebook series* · 00 index · [01 model and sharp stage →](01-model-and-sharp-stage.ipynb)

One plant carried through every method, in the style of the *Control Tutorials for MATLAB and
Simulink*: a DC motor's roller drives a bicycle wheel through a friction contact whose slip both
transmits the force and wears the surfaces (Rodriguez, Martinez & Bérenguer, *Deterioration
modelling of contact surfaces for a friction drive system*, ESREL 2016). The notebooks rebuild the
paper's results (Figs. 5–13) with the `fdlab` package, then go beyond it: linear analysis,
estimation of the hidden wear, prognosis of the remaining life, and a controller that trades
performance for life.
"""
        ),
        md(
            """
## Learning goals

By the end of the series you can

1. model a physical degradation process as a state of a dynamical system (the paper's eqs. 1–33)
   and check the model with an energy balance;
2. simulate a stiff two-time-scale system correctly and fast, and recognise the numerical traps;
3. quantify uncertainty on a failure time by Monte Carlo;
4. linearise, estimate and predict: python-control, EKF/UKF with filterpy, RUL metrics;
5. design a reliability-adaptive controller against a specification, not a number.

Prerequisites for the whole series: Python with numpy, a first course in ODEs; control and
estimation are introduced where they are used.
"""
        ),
        code(INSTALL_CELL),
        md(
            """
## The series

Each notebook builds on the previous ones; the *prerequisites* column says which.
"""
            + "\n"
            + series_table()
        ),
        md(
            """
## How each notebook is built

Every notebook follows one template, so you always know where to look:

1. **Title** and the place in the series (links to the previous and next notebook);
2. **Learning goals** — what you can do afterwards;
3. **The idea** in a few lines, with the paper's equation numbers;
4. **Short code cells** that call `fdlab` helpers — set-up and plotting live in the package
   (`fdlab.paper`, `fdlab.course`, `fdlab.plots`, …), so each cell shows only the idea being taught;
5. an **interpretation** after each plot, stating the numbers it shows;
6. a **Recap**;
7. a link to its **Exercises** in `../exercises/`.

The numbers quoted in the interpretations are those the cells print; if you change a parameter,
read the printed values, not the text.

## How to run the notebooks

**Locally** (a checkout of the repository, Python ≥ 3.11):

```bash
python -m venv .venv && . .venv/bin/activate
pip install -e ".[test,notebooks]"
jupyter lab notebooks/00-index.ipynb
```

**In CI** every notebook is executed top to bottom by pytest with nbmake (the project's pytest
configuration collects `notebooks/`), with a non-interactive plotting back-end:

```bash
MPLBACKEND=Agg python -m pytest --nbmake notebooks/          # all notebooks
MPLBACKEND=Agg python -m pytest --nbmake notebooks/02-life-and-duty-cycle.ipynb
```

Each notebook runs in well under 90 s on a 2-core machine.

**On a fresh Colab-like kernel** the first code cell of every notebook installs `fdlab` when
it is missing: from the checkout the notebook sits in (`pip install -e ..`), else from
`$FDLAB_SOURCE` (a path, a wheel or a git URL). So clone the repository (or set
`FDLAB_SOURCE`) and open the notebook from its `notebooks/` folder; the cell then re-reads the
site-packages (`site.main()`) so the fresh install imports in the same running kernel.

**Outputs are not stored in git.** Notebooks are committed with no outputs and no execution
counts. Install the git filter once per clone, and git strips outputs as you commit:

```bash
pip install nbstripout           # part of the `notebooks` extra
nbstripout --install             # writes the filter into .git/config (.gitattributes names it)
```

Without the filter installed the attribute in `.gitattributes` is ignored by git (harmless), and
`tests/test_notebooks_clean.py` fails on any committed notebook that still has outputs — run
`nbstripout notebooks/*.ipynb` before committing. The notebooks are generated by small scripts,
`python notebooks/_build/build_<name>.py`; edit the script, not the notebook, and rebuild.

## Exercises and `fdlab check`

The exercises live in [`../exercises/`](../exercises/), one folder per exercise: a `README.md`
(the goal and what is checked), a student file with `TODO`s that fails as shipped, and levelled
hints. Work from the repository's root folder (the checker looks for `./exercises`, or the
folder named by `--root` or `$FDLAB_EXERCISES`); if the folders are not there yet,
`fdlab check --reset --all` creates them from the copies shipped inside fdlab. The checker compares your functions with fdlab's reference implementations on randomised
inputs, and judges designs by their specification (a PI design by its margins and step response, a
filter by its consistency), never by exact values. The student loop:

```bash
fdlab check --list               # every exercise with its status and a progress bar
fdlab check                      # check the next unsolved exercise
fdlab check EXERCISE             # check one exercise (the folder name, or a prefix: 01)
fdlab check EXERCISE --hint      # a hint; --level N for the next, more explicit one
fdlab check EXERCISE --reset     # restore the pristine student file
fdlab check --watch              # re-check on every save
fdlab check EXERCISE --file my.py  # check another file against EXERCISE
fdlab check --all --json         # everything, as JSON (name, status, score, max_score, checks)
```

A check prints pass or fail with the author's feedback and points (never the expected answer);
the exit code is non-zero while anything fails. Teachers grade a folder of submissions with
`fdlab grade SUBMISSIONS_DIR --jobs N --out grades.csv`.

The commands available in this installation:
"""
        ),
        code(
            """
import subprocess, sys

def fdlab_cli(*args):  # run the `fdlab` command and show what it prints
    out = subprocess.run([sys.executable, "-m", "fdlab", *args], capture_output=True, text=True)
    print(out.stdout or out.stderr)

fdlab_cli("--help")
"""
        ),
        md(
            """
And the exercises with their status (this notebook runs in `notebooks/`, hence `--root`):
"""
        ),
        code('fdlab_cli("check", "--list", "--root", "../exercises")'),
        md(
            """
## Recap

- Eight notebooks, one plant: model → life → Monte Carlo → linear analysis → estimation →
  prognosis → reliability-adaptive control. Start with
  [01 — the model and the sharp stage](01-model-and-sharp-stage.ipynb).
- Each notebook: learning goals, the idea with equation numbers, short cells calling `fdlab`,
  an interpretation after each plot, a recap and its exercises.
- Run locally with Jupyter, in CI with `pytest --nbmake`, on a fresh kernel via the install cell;
  commit notebooks without outputs (`nbstripout`).

## Exercises

All exercises: [`../exercises/`](../exercises/); start the loop with `fdlab check --list`.
"""
        ),
    ]


if __name__ == "__main__":
    print(write(cells(), NAME))
