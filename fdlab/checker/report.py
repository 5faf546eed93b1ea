"""Human-readable output of the checker: one exercise, a summary, the list with progress."""

from __future__ import annotations

from .verdict import ExerciseResult

__all__ = ["format_result", "format_summary", "progress_bar", "isolation_note", "MARKS"]

MARKS = {
    "pass": "✓",
    "fail": "✗",
    "error": "!",
    "timeout": "⏱",
    "pending": "·",
    "missing": "?",
    "manual": "✎",
}


def format_result(r: ExerciseResult, *, show_output: bool = True) -> str:
    """The verdict on one exercise: a headline, one line per check, the student's output."""
    lines = [
        f"{MARKS.get(r.status, ' ')} {r.name}: {r.status.upper()}  "
        f"{r.score:g}/{r.max_score:g} points  ({r.wall_s:.1f} s, seed {r.seed}, "
        f"isolation: {r.isolation or 'none'})"
    ]
    if r.message:
        lines.append(f"  reason: {r.message}")
    for c in r.checks:
        mark = MARKS.get(c.status, " ")
        lines.append(f"  {mark} [{c.points:g}/{c.max_points:g}] {c.name}")
        if c.status == "fail":
            lines.append(f"      {c.message}")
    for a in r.manual:
        state = (
            f"answered ({a.words} words); your teacher grades it"
            if a.answered
            else f'not answered yet: write your answer in {a.name} = """..."""'
        )
        lines.append(f"  {MARKS['manual']} [manual, {a.points:g} points] {a.name}: {state}")
    n_run = r.n_run
    if r.checks and n_run < len(r.checks):
        lines.append(f"  {n_run} of {len(r.checks)} checks ran")
    if show_output and r.output.strip() and r.status != "pass":
        tail = r.output.rstrip().splitlines()[-12:]
        lines.append("  output of your code (last lines):")
        lines.extend(f"    | {t}" for t in tail)
    return "\n".join(lines)


def format_summary(results: list[ExerciseResult], total: int | None = None) -> str:
    """An honest one-paragraph summary: what ran, what passed, the points."""
    counts = {s: sum(r.status == s for r in results) for s in ("pass", "fail", "error", "timeout")}
    score = sum(r.score for r in results)
    max_score = sum(r.max_score for r in results)
    parts = [f"{n} {s}" for s, n in counts.items() if n]
    ran = f"{len(results)} exercise(s) checked"
    if total is not None and total != len(results):
        ran += f" of {total}"
    checks = sum(len(r.checks) for r in results)
    checks_run = sum(r.n_run for r in results)
    return (
        f"{ran}: {', '.join(parts) or 'nothing'}; {score:g}/{max_score:g} points; "
        f"{checks_run} of {checks} checks ran"
    )


def isolation_note(mode: str, note: str) -> str:
    """One line saying how student code is run (a warning without namespaces)."""
    if mode == "namespaces":
        return f"isolation: namespaces ({note})"
    return (
        f"isolation: process only ({note}): the checked code runs with your user's rights "
        "and can read your files"
    )


def progress_bar(done: int, total: int, width: int = 30) -> str:
    filled = round(width * done / total) if total else width
    return f"[{'#' * filled}{'-' * (width - filled)}] {done}/{total} exercises done"
