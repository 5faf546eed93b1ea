"""``fdlab check``: the student loop (rustlings-style) over the graded exercises.

Exercises live in ``--root DIR``, else ``$FDLAB_EXERCISES``, else ``./exercises``;
``fdlab check --reset --all`` creates them there. Every check says how the code was run
(``isolation``: ``namespaces`` or ``process``). ``--self-test`` and ``EX --solution`` (the
reference solution, shown only once the student's current file passes) need the
teacher's solutions (``--solutions DIR``, ``$FDLAB_SOLUTIONS`` or ``./teacher/solutions``;
a pip install has none). ``--checkpoint NAME VALUE`` judges a notebook checkpoint as
``fdlab.checkpoint`` does. Exit code: 0 when everything checked passes, 1 when anything
fails, errors or times out, 2 for bad input.
"""

from __future__ import annotations

import argparse

from ._common import add_seed_and_timeout

HELP = (
    "check your exercise solutions (next unsolved, one, --all, --list, --hint, --watch, "
    "--solution, --checkpoint)"
)


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "exercise",
        nargs="?",
        metavar="EX",
        help="exercise name or unique prefix (default: the next unsolved one)",
    )
    p.add_argument("--all", action="store_true", help="check every exercise")
    p.add_argument("--file", metavar="PATH", help="check this file instead of the exercise's")
    p.add_argument("--list", action="store_true", help="list exercises with status and progress")
    p.add_argument("--hint", action="store_true", help="show a hint for EX")
    p.add_argument("--level", default="1", metavar="N", help="hint level (1 = gentlest)")
    p.add_argument(
        "--reset",
        action="store_true",
        help="restore the pristine file of EX (or --all); a changed file is backed up",
    )
    p.add_argument("--watch", action="store_true", help="re-check on every save")
    p.add_argument(
        "--solution",
        action="store_true",
        help="check EX and, if your file passes, show the reference solution "
        "(from the teacher's folder: --solutions DIR, $FDLAB_SOLUTIONS or ./teacher/solutions)",
    )
    p.add_argument(
        "--checkpoint",
        nargs=2,
        metavar=("NAME", "VALUE"),
        help="judge a notebook checkpoint's value as fdlab.checkpoint does "
        "(VALUE: a number, or a JSON list for several)",
    )
    p.add_argument(
        "--self-test",
        action="store_true",
        help="verify every pristine exercise fails and every reference solution passes",
    )
    p.add_argument(
        "--solutions",
        metavar="DIR",
        help="the teacher's solutions for --self-test and --solution "
        "(default: $FDLAB_SOLUTIONS, else ./teacher/solutions)",
    )
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument(
        "--root", metavar="DIR", help="exercises folder (default: $FDLAB_EXERCISES or ./exercises)"
    )
    add_seed_and_timeout(
        p, seed_help="seed of the random test inputs (default: fresh)", per="exercise"
    )
    p.add_argument("--memory-mb", metavar="MB", default="1536", help="memory limit [MB]")


def _limits(args: argparse.Namespace, ex):
    from ..checker.runner import Limits
    from ._common import bounded_int, positive_float

    timeout = (
        ex.timeout_s if args.timeout is None else positive_float(args.timeout, "--timeout", "s")
    )
    return Limits(timeout_s=timeout, memory_mb=bounded_int(args.memory_mb, "--memory-mb", 256))


def _seed(args: argparse.Namespace) -> int | None:
    from ._common import bounded_int

    return None if args.seed is None else bounded_int(args.seed, "--seed", 0)


def run(args: argparse.Namespace) -> int:
    from ..checker import registry, workspace
    from ._common import bounded_int

    names = ("all", "list", "hint", "reset", "watch", "self_test", "solution", "checkpoint")
    modes = [m for m in names if getattr(args, m)]
    if len([m for m in modes if m not in ("all",)]) > 1 or (
        "all" in modes and modes not in (["all"], ["all", "reset"], ["all", "list"])
    ):
        raise ValueError(
            f"choose one of --all, --list, --hint, --reset, --watch, --self-test, --solution, "
            f"--checkpoint; got {', '.join('--' + m.replace('_', '-') for m in modes)}"
        )
    if args.checkpoint:
        return _checkpoint(args)
    if args.file and (args.all or not args.exercise):
        raise ValueError("--file PATH needs one exercise: fdlab check EX --file PATH")
    level = bounded_int(args.level, "--level", 1)
    root = workspace.resolve_root(args.root)
    ex = registry.get(args.exercise) if args.exercise else None

    if args.self_test:
        return _self_test(args)
    if args.list:
        return _list(args, root)
    if args.hint:
        return _hint(args, ex, level)
    if args.reset:
        return _reset(args, root, ex)
    if args.solution:
        return _solution(args, root, ex)
    if args.watch:
        return _watch(args, root, ex)
    return _check(args, root, ex)


def _checkpoint(args: argparse.Namespace) -> int:
    import json
    import math

    from ..checker.checkpoint import checkpoint
    from ._common import emit_json

    if args.exercise or args.file:
        raise ValueError("--checkpoint NAME VALUE takes no exercise and no --file")
    name, text = args.checkpoint
    try:
        value = json.loads(text)
    except ValueError:
        raise ValueError(
            f"--checkpoint VALUE must be a number or a JSON list of numbers, got {text!r}"
        ) from None
    if isinstance(value, bool) or not (
        isinstance(value, (int, float))
        or (isinstance(value, list) and all(isinstance(v, (int, float)) for v in value))
    ):
        raise ValueError(
            f"--checkpoint VALUE must be a number or a JSON list of numbers, got {text!r}"
        )
    if any(not math.isfinite(v) for v in (value if isinstance(value, list) else [value])):
        raise ValueError(f"--checkpoint VALUE must be finite, got {text!r}")
    result = checkpoint(name, value)
    if args.json:
        emit_json(result.to_dict())
    else:
        print(result)
    return 0 if result.passed else 1


def _solution(args: argparse.Namespace, root, ex) -> int:
    from pathlib import Path

    from ..checker import workspace
    from ..checker.checking import Session
    from ..checker.teacher import resolve_solutions, solution_file
    from ._common import emit_json

    if ex is None:
        raise ValueError("--solution needs an exercise: fdlab check EX --solution")
    path = Path(args.file) if args.file else workspace.student_path(root, ex)
    if not args.file:
        _need_root(root)
    session = Session((ex,), hash_libraries=False)
    if not args.json:
        from ..checker.report import isolation_note

        print(isolation_note(session.iso.mode, session.iso.note), flush=True)
    r = _check_one(args, root, ex, session, args.file)
    out = {"name": ex.name, "status": r.status, "result": r.as_dict(), "solution": None}
    if r.status != "pass":
        if args.json:
            emit_json(out | {"reason": "the reference solution is shown once your file passes"})
        else:
            print(f"the reference solution is shown once {path.name} passes: fix it first")
        return 1
    folder = resolve_solutions(args.solutions)  # one-line error if there is none
    target = solution_file(folder, ex)
    if not target.is_file():
        raise ValueError(
            f"{ex.name}: no reference solution at {target}; the solutions are not part of "
            "an installed fdlab: ask your teacher for them"
        )
    text = target.read_text(encoding="utf-8")
    if args.json:
        emit_json(out | {"solution": text, "solution_file": str(target)})
    else:
        print(f"\nyour file passes: the reference solution ({target})\n")
        print(text)
    return 0


def _need_root(root) -> None:
    if not root.is_dir():
        raise ValueError(
            f"no exercises folder at {root}: run `fdlab check --reset --all` to create it there, "
            "or pass --root DIR / set FDLAB_EXERCISES"
        )


def _list(args: argparse.Namespace, root) -> int:
    from ..checker import registry, workspace
    from ..checker.report import MARKS, progress_bar
    from ._common import emit_json

    rows = [(ex, workspace.status(root, ex)) for ex in registry.EXERCISES]
    done = sum(s == "pass" for _e, s in rows)
    if args.json:
        emit_json(
            {
                "root": str(root),
                "done": done,
                "total": len(rows),
                "exercises": [
                    {
                        "name": e.name,
                        "status": s,
                        "notebook": e.notebook,
                        "title": e.title,
                        "file": str(workspace.student_path(root, e)),
                        "manual": [q.name for q in e.manual],
                    }
                    for e, s in rows
                ],
            }
        )
        return 0
    print(f"exercises in {root}")
    for e, s in rows:
        print(f"  {MARKS.get(s, ' ')} {s:<8} {e.name:<28} {e.title}")
    print(progress_bar(done, len(rows)))
    print(
        "status: pass/fail/error/timeout = last verdict on the current file; "
        "pending = not checked since it changed"
    )
    return 0


def _hint(args: argparse.Namespace, ex, level: int) -> int:
    from ..checker import workspace
    from ._common import emit_json

    if ex is None:
        raise ValueError("--hint needs an exercise: fdlab check EX --hint [--level N]")
    hints = workspace.hints(ex)
    if level > len(hints):
        raise ValueError(f"--level must be in 1..{len(hints)} for {ex.name}, got {level}")
    if args.json:
        emit_json({"name": ex.name, "level": level, "levels": len(hints), "hint": hints[level - 1]})
        return 0
    print(f"{ex.name}: hint {level} of {len(hints)}\n")
    print(hints[level - 1])
    if level < len(hints):
        print(f"\n(more: fdlab check {ex.name} --hint --level {level + 1})")
    return 0


def _reset(args: argparse.Namespace, root, ex) -> int:
    from ..checker import registry, workspace
    from ._common import emit_json

    if ex is None and not args.all:
        raise ValueError("--reset needs an exercise (fdlab check EX --reset) or --all")
    targets = registry.EXERCISES if ex is None else (ex,)
    done = []
    for e in targets:
        path, backup = workspace.reset(root, e)
        done.append({"name": e.name, "file": str(path), "backup": str(backup) if backup else None})
        if not args.json:
            extra = f" (your version is saved as {backup.name})" if backup else ""
            print(f"reset {path}{extra}")
    if args.json:
        emit_json({"root": str(root), "exercises": done})
    return 0


def _print_result(args: argparse.Namespace, r) -> None:
    from ..checker.report import format_result

    if not args.json:
        print(format_result(r), flush=True)


def _check_one(args: argparse.Namespace, root, ex, session, file=None):
    from pathlib import Path

    from ..checker import workspace

    path = Path(file) if file else workspace.student_path(root, ex)
    r = session.check(ex, path, seed=_seed(args), limits=_limits(args, ex))
    workspace.record(root, ex, path, r.status, r.score, r.max_score)
    _print_result(args, r)
    return r


def _check(args: argparse.Namespace, root, ex) -> int:
    from ..checker import registry, workspace
    from ..checker.report import format_summary
    from ._common import emit_json

    if args.file:
        targets = [ex]
    else:
        _need_root(root)
        if args.all:
            targets = list(registry.EXERCISES)
        elif ex is not None:
            targets = [ex]
        else:
            nxt = workspace.next_unsolved(root)
            if nxt is None:
                if args.json:
                    emit_json({"exercises": [], "summary": "every exercise passes"})
                else:
                    print("every exercise passes (fdlab check --list). Well done!")
                return 0
            targets = [nxt]
    from ..checker.checking import Session
    from ..checker.report import isolation_note

    session = Session(tuple(targets), hash_libraries=False)
    if not args.json:
        print(isolation_note(session.iso.mode, session.iso.note), flush=True)
    results = []
    interrupted = False
    try:
        for e in targets:
            results.append(_check_one(args, root, e, session, args.file))
    except KeyboardInterrupt:
        interrupted = True
    summary = format_summary(results, len(targets))
    if interrupted:
        summary += " (interrupted)"
    if args.json:
        emit_json(
            {
                "exercises": [r.as_dict() for r in results],
                "summary": summary,
                "score": sum(r.score for r in results),
                "max_score": sum(r.max_score for r in results),
                "interrupted": interrupted,
                "isolation": session.iso.to_dict(),
            }
        )
    else:
        if len(targets) > 1 or interrupted:
            print(summary)
        if len(results) == 1 and not args.all and not args.file:
            r = results[0]
            if r.status == "pass":
                nxt = workspace.next_unsolved(root)
                print(f"next: fdlab check {nxt.name}" if nxt else "every exercise passes!")
            else:
                print(
                    f"edit {workspace.student_path(root, registry.get(r.name))}; "
                    f"a hint: fdlab check {r.name} --hint"
                )
    if interrupted:
        return 130
    return 0 if results and all(r.status == "pass" for r in results) else 1


def _watch(args: argparse.Namespace, root, ex) -> int:
    from ..checker import registry, workspace
    from ..checker.checking import Session
    from ..checker.report import isolation_note
    from ..checker.watch import watch_loop

    _need_root(root)
    if args.json:
        raise ValueError("--watch prints for a person; it has no --json form")
    session = Session(registry.EXERCISES, hash_libraries=False)
    print(isolation_note(session.iso.mode, session.iso.note), flush=True)
    first = [ex]

    def next_exercise():
        if first and first[0] is not None:
            return first.pop()
        first.clear()
        return workspace.next_unsolved(root)

    def run_check(e) -> str:
        print(f"\n--- checking {e.name} ---", flush=True)
        return _check_one(args, root, e, session).status

    return watch_loop(
        next_exercise,
        lambda e: workspace.student_path(root, e),
        run_check,
        lambda s: print(s, flush=True),
    )


def _self_test(args: argparse.Namespace) -> int:
    from ..checker import registry
    from ..checker.checking import Session, self_test
    from ..checker.report import isolation_note
    from ..checker.teacher import resolve_solutions
    from ._common import emit_json

    solutions = resolve_solutions(args.solutions)
    exercises = registry.EXERCISES if args.exercise is None else (registry.get(args.exercise),)
    limits = None if args.timeout is None else _limits(args, exercises[0])
    session = Session(exercises)
    if not args.json:
        print(isolation_note(session.iso.mode, session.iso.note), flush=True)
    rows = self_test(
        exercises, solutions=solutions, seed=_seed(args), limits=limits, session=session
    )
    for row in rows:
        if not args.json:
            mark = "ok  " if row.ok else "FAIL"
            print(
                f"{mark} {row.name:<28} pristine: {row.pristine.status:<7} "
                f"(want fail)  solution: {row.solution.status:<7} (want pass)  "
                f"[{row.pristine.wall_s:.1f} s + {row.solution.wall_s:.1f} s]",
                flush=True,
            )
            for r, want in ((row.pristine, "fail"), (row.solution, "pass")):
                if r.status != want:
                    print(
                        "     "
                        + "\n     ".join(f"{c.status}: {c.name}: {c.message}" for c in r.checks)
                        + (f"\n     reason: {r.message}" if r.message else "")
                    )
    ok = all(r.ok for r in rows)
    if args.json:
        emit_json(
            {
                "ok": ok,
                "solutions": str(solutions),
                "isolation": session.iso.to_dict(),
                "exercises": [
                    {
                        "name": r.name,
                        "ok": r.ok,
                        "pristine": r.pristine.as_dict(),
                        "solution": r.solution.as_dict(),
                    }
                    for r in rows
                ],
            }
        )
    else:
        print(f"self-test: {sum(r.ok for r in rows)} of {len(rows)} exercises ok")
    return 0 if ok else 1
