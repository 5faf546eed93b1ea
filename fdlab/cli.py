"""The ``fdlab`` command: thin argument parsing over the sub-command modules.

Each sub-command lives in ``fdlab/commands/<name>.py`` and defines ``HELP`` (one line),
``add_arguments(parser)`` and ``run(args) -> int``. Those modules import only the
standard library at import time, so ``fdlab --help`` stays fast; the heavy imports
(scipy, matplotlib, …) happen inside ``run``.

Bad input (an :class:`fdlab.params.InputError` from validation, see
:func:`fdlab._errors.is_input_error` for the rule, or a value argparse rejects, e.g. one
outside ``choices=``) becomes a one-line error and exit code 2. Any other exception is a
bug and keeps its traceback; so does a sub-command module that fails to import.
"""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence
from types import ModuleType
from typing import NoReturn

from ._errors import is_input_error

__all__ = ["main", "COMMANDS", "build_parser", "OneLineErrorParser"]

# name -> module; every one must import (a failure is a packaging bug, never skipped)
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
        """Print ``message`` on one line and exit with code 2.

        Parameters
        ----------
        message : str
            What argparse rejected.
        """
        self.exit(2, f"{self.prog}: error: {message}\n")


def _commands() -> dict[str, ModuleType]:
    return {name: importlib.import_module(path) for name, path in COMMANDS.items()}


def build_parser() -> argparse.ArgumentParser:
    """Build the ``fdlab`` parser, one sub-parser per entry of :data:`COMMANDS`.

    Returns
    -------
    argparse.ArgumentParser
        Each sub-parser's defaults carry the ``run`` function of its module.
    """
    parser = OneLineErrorParser(
        prog="fdlab",
        description="Friction-drive deterioration workbench (ESREL 2016 roller-on-tire model).",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name, mod in _commands().items():
        p = sub.add_parser(name, help=mod.HELP, description=mod.HELP)
        mod.add_arguments(p)
        p.set_defaults(_run=mod.run)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the ``fdlab`` command line.

    Parameters
    ----------
    argv : sequence of str, optional
        The arguments after ``fdlab``; default ``sys.argv[1:]``.

    Returns
    -------
    int
        The exit code: 0 on success, 2 for bad input (one line on stderr), 130 when
        interrupted; a sub-command may return its own (e.g. 1 for a failed check).
    """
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
        if not is_input_error(exc):
            raise  # an internal error: keep its traceback
        print(f"fdlab {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except BrokenPipeError:  # e.g. `fdlab ... --json | head`
        return 0
    except KeyboardInterrupt:
        print(f"fdlab {args.command}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
