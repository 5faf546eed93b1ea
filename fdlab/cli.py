"""The ``fdlab`` command: thin argument parsing over the sub-command modules.

Each sub-command lives in ``fdlab/commands/<name>.py`` and defines ``HELP`` (one line),
``add_arguments(parser)`` and ``run(args) -> int``. Those modules import only the
standard library at import time, so ``fdlab --help`` stays fast; the heavy imports
(scipy, matplotlib, …) happen inside ``run``.

Bad input (``ValueError`` from validation, or a value argparse rejects, e.g. one outside
``choices=``) becomes a one-line error and exit code 2.
"""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence
from typing import NoReturn

__all__ = ["main", "COMMANDS", "build_parser", "OneLineErrorParser"]

# name -> module; a module that does not exist (yet) is skipped.
COMMANDS = {
    "simulate": "fdlab.commands.simulate",
    "reproduce": "fdlab.commands.reproduce",
    "mc": "fdlab.commands.mc",
    "linearize": "fdlab.commands.linearize",
    "estimate": "fdlab.commands.estimate",
    "rul": "fdlab.commands.rul",
    "fit": "fdlab.commands.fit",
    "control": "fdlab.commands.control",
    "check": "fdlab.commands.check",
    "grade": "fdlab.commands.grade",
}


class OneLineErrorParser(argparse.ArgumentParser):
    """An ``ArgumentParser`` whose errors are one line on stderr (no usage block), exit 2."""

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"{self.prog}: error: {message}\n")


def _available() -> dict[str, object]:
    mods: dict[str, object] = {}
    for name, path in COMMANDS.items():
        try:
            mods[name] = importlib.import_module(path)
        except ModuleNotFoundError as exc:
            if exc.name != path:
                raise
    return mods


def build_parser() -> argparse.ArgumentParser:
    parser = OneLineErrorParser(
        prog="fdlab",
        description="Friction-drive deterioration workbench (ESREL 2016 roller-on-tire model).",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name, mod in _available().items():
        p = sub.add_parser(name, help=mod.HELP, description=mod.HELP)  # type: ignore[attr-defined]
        mod.add_arguments(p)  # type: ignore[attr-defined]
        p.set_defaults(_run=mod.run)  # type: ignore[attr-defined]
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # --help (0) or a rejected argument (2)
        return exc.code if isinstance(exc.code, int) else 2
    if not getattr(args, "_run", None):
        parser.print_help()
        return 2
    try:
        return int(args._run(args) or 0)
    except ValueError as exc:
        print(f"fdlab {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except BrokenPipeError:  # e.g. `fdlab ... --json | head`
        return 0
    except KeyboardInterrupt:
        print(f"fdlab {args.command}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
