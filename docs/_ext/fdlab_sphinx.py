"""Sphinx extension of the fdlab site: pages generated from the code, so they cannot drift.

At ``config-inited`` (before autosummary and before Sphinx looks for sources) it writes

* ``api/``: the API reference, one page per public name, walked from ``fdlab.__all__``
  (and the ``__all__`` of every fdlab module or subpackage named there);
* ``course/``: the course notebooks, copied from ``<repo>/notebooks`` because Sphinx reads
  only inside its source directory. A notebook's jupytext MyST text (``NN-name.md``) is
  preferred to its ``.ipynb``; links that leave ``notebooks/`` are pointed at the repository.
  A file is rewritten only when its content changes, so cached builds stay cached.

Directives: ``fdlab-cli`` (every sub-command of ``fdlab``, from its argparse parser),
``fdlab-table3`` (Table 3 and the wear law, from :data:`fdlab.params.PAPER` and the
docstrings' units) and ``fdlab-exercises`` (the exercises of each notebook, from the checker's
registry).
"""

from __future__ import annotations

import argparse
import functools
import importlib
import inspect
import json
import re
import tomllib
import types
from collections.abc import Iterator
from pathlib import Path

from docutils import nodes
from docutils.parsers.rst import Directive
from docutils.parsers.rst import Parser as RstParser
from docutils.utils import new_document
from sphinx.application import Sphinx
from sphinx.config import Config

__all__ = [
    "setup",
    "api_pages",
    "api_aliases",
    "course_files",
    "cli_rst",
    "table3_rows",
    "learning_goals",
]

API_DIR = "api"
COURSE_DIR = "course"
NOTEBOOK_NAME = re.compile(r"^\d\d-[\w-]+$")
COLAB_BADGE = "https://colab.research.google.com/assets/colab-badge.svg"
LOCAL_BADGE = "../_static/colab-badge.svg"


# --- small helpers ------------------------------------------------------------------------
def write_if_changed(path: Path, text: str) -> bool:
    """Write ``text`` to ``path`` unless it already holds exactly that; True if written."""
    if path.exists() and path.read_text(encoding="utf-8") == text:
        return False
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text, encoding="utf-8")
    return True


def _prune(folder: Path, keep: set[Path]) -> None:
    """Remove generated files in ``folder`` that are no longer generated."""
    if folder.is_dir():
        for f in folder.rglob("*"):
            if f.is_file() and f not in keep:
                f.unlink()


def _rst_escape(text: str) -> str:
    return re.sub(r"([\\*`|_])", r"\\\1", text)


def _title(text: str, mark: str = "=") -> list[str]:
    return [text, mark * len(text), ""]


# --- API reference ------------------------------------------------------------------------
def _is_dedupable(obj: object) -> bool:
    """Objects documented once even when exported under several names."""
    if inspect.isclass(obj) or inspect.isfunction(obj):
        return True
    return type(obj).__module__.startswith("fdlab") and not inspect.ismodule(obj)


def _public(module: types.ModuleType) -> list[str]:
    names = getattr(module, "__all__", None)
    if names is None:
        raise ValueError(f"{module.__name__} has no __all__: the reference needs one")
    return list(names)


def _walk(root: str) -> Iterator[tuple[str, list[tuple[str, object]]]]:
    """Breadth-first (module name, [(name, object)]) over ``root`` and the modules it exports."""
    queue, seen = [root], set()
    while queue:
        modname = queue.pop(0)
        if modname in seen:
            continue
        seen.add(modname)
        module = importlib.import_module(modname)
        members = [(n, getattr(module, n)) for n in _public(module)]
        yield modname, members
        for n, obj in members:
            if inspect.ismodule(obj) and obj.__name__.startswith("fdlab"):
                queue.append(f"{modname}.{n}")


def _home(obj: object, exporters: list[str]) -> str:
    """Choose the module whose page documents ``obj``.

    Where it is defined if that module exports it, else the deepest module that does
    (``fdlab.params`` before ``fdlab``).
    """
    defined = getattr(obj, "__module__", None) if inspect.isclass(obj) or callable(obj) else None
    if defined in exporters:
        return defined
    return max(exporters, key=lambda m: (m.count("."), -exporters.index(m)))


Catalogue = tuple[
    list[tuple[str, list[tuple[str, object]]]], dict[int, list[str]], dict[tuple[int, str], str]
]


def _catalogue(roots: list[str]) -> Catalogue:
    """Walk ``roots``: the modules, the modules exporting each object, its name in each."""
    modules: list[tuple[str, list[tuple[str, object]]]] = []
    for root in roots:
        modules.extend(m for m in _walk(root) if m[0] not in {n for n, _ in modules})
    exporters: dict[int, list[str]] = {}
    names: dict[tuple[int, str], str] = {}  # (object, module) -> its name there
    for modname, members in modules:
        for name, obj in members:
            if _is_dedupable(obj):
                exporters.setdefault(id(obj), []).append(modname)
                names[id(obj), modname] = name
    return modules, exporters, names


def api_aliases(roots: list[str]) -> dict[str, str]:
    """``{public name: documented name}`` for every object exported away from its page.

    ``fdlab.simulate`` → ``fdlab.simulation.simulate``, ``fdlab.estimation.DriveEstimator``
    → ``fdlab.estimation.filters.DriveEstimator``: a cross-reference may use any public
    name of an object, as the code does (see :func:`_resolve_alias`).
    """
    modules, exporters, names = _catalogue(roots)
    out: dict[str, str] = {}
    for modname, members in modules:
        for name, obj in members:
            if _is_dedupable(obj):
                home = _home(obj, exporters[id(obj)])
                if home != modname:
                    out[f"{modname}.{name}"] = f"{home}.{names[id(obj), home]}"
    return out


def api_pages(roots: list[str]) -> dict[str, str]:
    """Write the reST pages of the API reference: ``{relative path: text}`` (no ``api/``).

    ``index.rst`` lists the modules; each module named in an ``__all__`` gets
    ``<module>.rst``, whose autosummary tables give every member its own page under
    ``generated/``. An object exported by several modules (a class re-exported by
    ``fdlab``, say) has one page, in the module that defines it (see :func:`_home`); the
    other modules list it with a link to that page.
    """
    modules, exporters, names = _catalogue(roots)
    pages: dict[str, str] = {}
    for modname, members in modules:
        own, linked, submods = [], [], []
        for name, obj in members:
            if inspect.ismodule(obj) and obj.__name__.startswith("fdlab"):
                submods.append(f"{modname}.{name}")
                continue
            home = _home(obj, exporters[id(obj)]) if _is_dedupable(obj) else modname
            if home == modname:
                own.append(name)
            else:  # relative to this module where it lies below it (autosummary's rule)
                target = f"{home}.{names[id(obj), home]}"
                linked.append(target.removeprefix(f"{modname}."))
        pages[f"{modname}.rst"] = _module_page(modname, own, linked, submods)
    top = [m for m, _ in modules if m in roots]
    lines = _title("API reference")
    lines += [
        "Everything here is public: importable from the package it is listed under, documented",
        "with numpy-style docstrings (units in brackets, the paper's equation numbers).",
        "",
        ".. toctree::",
        "   :maxdepth: 1",
        "",
    ]
    lines += [f"   {m}" for m, _ in modules if m in top]
    lines += [f"   {m}" for m, _ in modules if m not in top]
    pages["index.rst"] = "\n".join(lines) + "\n"
    return pages


def _autosummary(entries: list[str], toctree: bool) -> list[str]:
    if not entries:
        return []
    lines = [".. autosummary::"]
    if toctree:
        lines += ["   :toctree: generated", "   :template: autosummary/fdlab-object.rst"]
    lines += ["   :nosignatures:", ""]
    return lines + [f"   {e}" for e in entries] + [""]


def _module_page(modname: str, own: list[str], linked: list[str], submods: list[str]) -> str:
    lines = _title(f"``{modname}``")
    lines += [f".. automodule:: {modname}", "   :no-members:", ""]
    if own or linked:
        lines += _title("Names", "-")
        lines += _autosummary(own, toctree=True)
        if linked:
            lines += ["Also exported here (each documented in its own module):", ""]
            lines += _autosummary(linked, toctree=False)
    if submods:
        lines += _title("Modules and subpackages", "-")
        lines += [f"* :mod:`{m}`" for m in submods] + [""]
    return "\n".join(lines) + "\n"


def _stubs(pages: dict[str, str]) -> set[str]:
    """File names of the object pages autosummary will generate for ``pages``."""
    out = set()
    for rel, text in pages.items():
        module = rel.removesuffix(".rst")
        for block in text.split(".. autosummary::")[1:]:
            if ":toctree: generated" in block.split("\n\n")[0]:
                out |= {f"{module}.{n}.rst" for n in re.findall(r"^   (\w+)$", block, re.M)}
    return out


def _write_api(srcdir: Path, roots: list[str]) -> None:
    folder = srcdir / API_DIR
    pages = api_pages(roots)
    for rel, text in pages.items():
        write_if_changed(folder / rel, text)
    stubs = {folder / "generated" / name for name in _stubs(pages)}
    _prune(folder, {folder / rel for rel in pages} | stubs)


# --- the course ---------------------------------------------------------------------------
def _repository_url(repo: Path) -> str | None:
    meta = tomllib.loads((repo / "pyproject.toml").read_text(encoding="utf-8"))
    return meta.get("project", {}).get("urls", {}).get("Repository")


def _fix_markdown(text: str, stems: dict[str, str], repo_url: str | None) -> str:
    """Point a notebook's links at their copies and outside ``notebooks/`` at the repository."""

    def link(match: re.Match[str]) -> str:
        label, target = match.group(1), match.group(2)
        path, _, anchor = target.partition("#")
        stem = Path(path).stem
        if "/" not in path and path.endswith((".ipynb", ".md")) and stem in stems:
            return f"[{label}]({stems[stem]}{'#' + anchor if anchor else ''})"
        if path.startswith("../"):
            if repo_url is None:
                return f"{label} (`{path[3:]}` in the repository)"
            return f"[{label}]({repo_url.rstrip('/')}/tree/main/{path[3:]})"
        return match.group(0)

    text = re.sub(r"(?<!!)\[([^\]]*)\]\(([^)\s]+)\)", link, text)
    return text.replace(COLAB_BADGE, LOCAL_BADGE)  # the badge image ships with the site


def _notebooks(repo: Path) -> dict[str, Path]:
    """``{stem: source}``: each course notebook once, its jupytext ``.md`` before its ``.ipynb``."""
    chosen: dict[str, Path] = {}
    nbdir = repo / "notebooks"
    for f in sorted(nbdir.glob("*.ipynb")) + sorted(nbdir.glob("*.md")):
        if NOTEBOOK_NAME.match(f.stem):
            chosen[f.stem] = f
    return chosen


def _markdown_of(source: Path) -> str:
    text = source.read_text(encoding="utf-8")
    if source.suffix == ".md":
        return text
    cells = json.loads(text)["cells"]
    return "\n\n".join("".join(c["source"]) for c in cells if c["cell_type"] == "markdown")


_ITEM = re.compile(r"^\s*(?:\d+\.|[-*])\s+(.*)$")


def learning_goals(repo: Path) -> dict[str, list[str]]:
    """``{notebook: [goal, ...]}``: the list under each notebook's "Learning goals" heading."""
    out: dict[str, list[str]] = {}
    for stem, source in _notebooks(repo).items():
        section = re.search(
            r"^#+\s*Learning goals\s*\n(.*?)(?=^#|\Z)", _markdown_of(source), re.M | re.S | re.I
        )
        if section is None:
            raise ValueError(f"notebook {source.name} has no 'Learning goals' section")
        items: list[str] = []
        for line in section.group(1).splitlines():
            item = _ITEM.match(line)
            if item:
                items.append(item.group(1).strip())
            elif items and line.startswith("   ") and line.strip():
                items[-1] += " " + line.strip()
        out[stem] = items
    return out


def course_files(repo: Path) -> dict[str, str]:
    """``{file name: text}`` of the course copied into the site: each notebook once."""
    chosen = _notebooks(repo)
    stems = {stem: f.name for stem, f in chosen.items()}
    url = _repository_url(repo)
    out: dict[str, str] = {}
    for f in chosen.values():
        text = f.read_text(encoding="utf-8")
        if f.suffix == ".md":
            out[f.name] = _fix_markdown(text, stems, url)
        else:
            nb = json.loads(text)
            for cell in nb["cells"]:
                if cell["cell_type"] == "markdown":
                    src = "".join(cell["source"])
                    cell["source"] = _fix_markdown(src, stems, url)
            out[f.name] = json.dumps(nb, indent=1, ensure_ascii=False) + "\n"
    index = _title("The course")
    index += [
        "The notebooks of the course, executed, with their figures. Each page can be",
        "downloaded or opened in Colab from its badge; the exercises are run with",
        ":doc:`fdlab check <../cli>`.",
        "",
        ".. toctree::",
        "   :maxdepth: 1",
        "",
    ]
    index += [f"   {stem}" for stem in chosen]
    out["index.rst"] = "\n".join(index) + "\n"
    return out


def _write_course(srcdir: Path) -> None:
    folder = srcdir / COURSE_DIR
    keep = set()
    for name, text in course_files(srcdir.parent).items():
        write_if_changed(folder / name, text)
        keep.add(folder / name)
    _prune(folder, keep)


# --- directives ---------------------------------------------------------------------------
class _RstDirective(Directive):
    """A directive whose content is reST generated by :meth:`lines`."""

    has_content = False

    def lines(self) -> list[str]:  # pragma: no cover - overridden
        raise NotImplementedError

    def run(self) -> list[nodes.Node]:
        # parsed as reST whatever the page's own syntax (a MyST page would read it as Markdown)
        doc = new_document(f"<{self.name}>", self.state.document.settings)
        RstParser().parse("\n".join(self.lines()), doc)
        return list(doc.children)


def _subcommands(parser: argparse.ArgumentParser) -> dict[str, argparse.ArgumentParser]:
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            return dict(action.choices)
    return {}


USAGE_WIDTH = 78  # characters of a usage line on the page


def cli_rst(parser: argparse.ArgumentParser) -> list[str]:
    """ReST for every sub-command: usage, description and a table of its arguments."""
    lines: list[str] = []
    for name, sub in _subcommands(parser).items():
        fmt = argparse.HelpFormatter(sub.prog, width=USAGE_WIDTH)
        lines += _title(f"``fdlab {name}``", "-")
        lines += [_rst_escape(sub.description or ""), "", ".. code-block:: text", ""]
        fmt.add_usage(sub.usage, sub._actions, sub._mutually_exclusive_groups)
        usage = fmt.format_help().strip()
        lines += ["   " + u for u in usage.splitlines()] + [""]
        lines += [".. list-table::", "   :header-rows: 1", "   :widths: 30 70", ""]
        lines += ["   * - argument", "     - meaning"]
        for action in sub._actions:
            if isinstance(action, argparse._HelpAction) or action.help == argparse.SUPPRESS:
                continue
            invocation = fmt._format_action_invocation(action)  # e.g. "--current A"
            helptext = fmt._expand_help(action) if action.help else ""
            if action.choices and not isinstance(action, argparse._SubParsersAction):
                helptext += f" (one of: {', '.join(map(str, action.choices))})"
            lines += [f"   * - ``{invocation}``", f"     - {_rst_escape(helptext)}"]
        lines += [""]
    return lines


class CliDirective(_RstDirective):
    """``.. fdlab-cli::``: the reference of every ``fdlab`` sub-command."""

    def lines(self) -> list[str]:
        from fdlab import cli

        return cli_rst(cli.build_parser())

    def run(self) -> list[nodes.Node]:
        """Each sub-command's section is a label ``cli-NAME`` (``{ref}`cli-check```)."""
        out = super().run()
        for section in out:
            if isinstance(section, nodes.section):
                name = section[0].astext().removeprefix("fdlab ")
                section["names"].append(f"cli-{name}")
                self.state.document.note_explicit_target(section, section)
        return out


_UNIT = re.compile(r"\[([^\]]+)\]")


def _documented(cls: type) -> dict[str, tuple[str, str]]:
    """``{field: (meaning, unit)}`` from a numpydoc ``Parameters`` section."""
    from numpydoc.docscrape import NumpyDocString

    out = {}
    for p in NumpyDocString(inspect.getdoc(cls) or "")["Parameters"]:
        desc = " ".join(p.desc)
        unit = _UNIT.search(desc)
        meaning = re.split(r"\s*\[|;", desc, maxsplit=1)[0].rstrip(". ")
        out[p.name] = (meaning, unit.group(1) if unit else "–")
    return out


def table3_rows() -> list[tuple[str, str, str, str]]:
    """(symbol, value, unit, meaning) of the paper's parameters, read from fdlab itself."""
    from fdlab import params

    paper = params.PAPER
    rows = []
    drive = _documented(params.DriveParams)
    for name in params.DRIVE_FIELDS:
        meaning, unit = drive[name]
        rows.append((name, f"{getattr(paper, name):.10g}", unit, meaning))
    wear = _documented(type(paper.wear))
    for name in params.WEAR_FIELDS:
        meaning, unit = wear[name]
        rows.append((name, f"{getattr(paper.wear, name):.10g}", unit, meaning))
    return rows


class Table3Directive(_RstDirective):
    """``.. fdlab-table3::``: Table 3 plus c, m, b as :data:`fdlab.params.PAPER` holds them."""

    def lines(self) -> list[str]:
        lines = [".. list-table::", "   :header-rows: 1", "   :widths: 10 15 25 50", ""]
        lines += ["   * - symbol", "     - value", "     - unit", "     - meaning"]
        for sym, value, unit, meaning in table3_rows():
            lines += [f"   * - :math:`{_latex(sym)}`", f"     - {value}"]
            lines += [f"     - {_rst_escape(unit)}", f"     - {_rst_escape(meaning)}"]
        return lines + [""]


def _latex(symbol: str) -> str:
    m = re.fullmatch(r"([A-Za-z]+?)(\d|m)?", symbol)
    if m and m.group(2) and len(symbol) > 1:
        return f"{m.group(1)}_{{{m.group(2)}}}"
    return symbol


class ExercisesDirective(_RstDirective):
    """``.. fdlab-exercises::``: notebook → exercises, from the checker's registry."""

    def lines(self) -> list[str]:
        from fdlab.checker import registry

        lines = [".. list-table::", "   :header-rows: 1", "   :widths: 30 30 40", ""]
        lines += ["   * - notebook", "     - exercise", "     - what the student writes"]
        for ex in registry.EXERCISES:
            lines += [f"   * - ``{ex.notebook}``", f"     - ``{ex.name}``"]
            lines += [f"     - {_rst_escape(ex.title)}"]
        return lines + [""]


def _md_inline(text: str) -> str:
    """Markdown emphasis/code of a goal as reST (the few forms the notebooks use)."""
    text = re.sub(r"`([^`]+)`", r"``\1``", text)
    text = re.sub(r"\$([^$]+)\$", r":math:`\1`", text)
    return re.sub(r"(?<![*\w])\*([^*]+)\*(?![*\w])", r"*\1*", text)


class OutcomesDirective(_RstDirective):
    """``.. fdlab-outcomes::``: each notebook's learning goals beside its exercises."""

    def lines(self) -> list[str]:
        from fdlab.checker import registry

        repo = Path(self.state.document.settings.env.srcdir).parent
        lines = [".. list-table::", "   :header-rows: 1", "   :widths: 20 55 25", ""]
        lines += ["   * - notebook", "     - learning outcomes", "     - exercises"]
        for stem, goals in learning_goals(repo).items():
            exercises = [f"``{ex.name}``" for ex in registry.EXERCISES if ex.notebook == stem]
            lines += [f"   * - :doc:`{stem} <course/{stem}>`", "     -"]
            lines += [""] + [f"       * {_md_inline(g)}" for g in goals] + [""]
            lines += [f"     - {', '.join(exercises) or '–'}"]
        return lines + [""]


class ExtrasDirective(_RstDirective):
    """``.. fdlab-extras::``: the optional dependency groups of ``pyproject.toml``."""

    def lines(self) -> list[str]:
        repo = Path(self.state.document.settings.env.srcdir).parent
        meta = tomllib.loads((repo / "pyproject.toml").read_text(encoding="utf-8"))
        lines = [".. list-table::", "   :header-rows: 1", "   :widths: 15 85", ""]
        lines += ["   * - extra", "     - what it installs"]
        for name, reqs in meta["project"].get("optional-dependencies", {}).items():
            lines += [f"   * - ``{name}``", f"     - {', '.join(f'``{r}``' for r in reqs)}"]
        return lines + [""]


PLACEHOLDER_REPOSITORY = "https://github.com/OWNER/fdlab"


class CodeDirective(Directive):
    """``.. fdlab-code:: LANG``: a code block in which ``{repository}`` is the project's URL."""

    has_content = True
    required_arguments = 1

    def run(self) -> list[nodes.Node]:
        repo = Path(self.state.document.settings.env.srcdir).parent
        url = _repository_url(repo) or PLACEHOLDER_REPOSITORY
        text = "\n".join(self.content).replace("{repository}", url)
        block = nodes.literal_block(text, text)
        block["language"] = self.arguments[0]
        return [block]


_LITERAL = re.compile(r"(``.+?``|`[^`]+`)")
_BARS = re.compile(r"\|(?=[^\s|])([^|\n]*?[^\s|\\])\|")


def escape_bars(line: str) -> str:
    """``|x|`` outside literals and roles, with escaped bars.

    fdlab's docstrings are plain text for ``help()`` as much as reST for this site, and they
    write absolute values as ``|G(jω)|``, which reST would read as a substitution.
    """
    parts = _LITERAL.split(line)
    return "".join(p if i % 2 else _BARS.sub(r"\\|\1\\|", p) for i, p in enumerate(parts))


def _escape_docstring(_app, _what, _name, _obj, _options, lines: list[str]) -> None:
    lines[:] = [escape_bars(line) for line in lines]


# --- wiring -------------------------------------------------------------------------------
def _prune_gallery(srcdir: Path) -> None:
    """Drop sphinx-gallery's output for examples that no longer exist (it keeps them)."""
    stems = [f.stem for f in (srcdir / "examples").glob("plot_*.py")]
    out = srcdir / "auto_examples"
    if out.is_dir():
        for f in out.rglob("*plot_*"):
            if f.is_file() and not any(stem in f.name for stem in stems):
                f.unlink()


@functools.cache
def _aliases(roots: tuple[str, ...]) -> dict[str, str]:
    return api_aliases(list(roots))


def _resolve_alias(app: Sphinx, env, node, contnode):
    """``missing-reference``: a public alias (``fdlab.simulate``) resolves to its page."""
    if node.get("refdomain") != "py":
        return None
    target = _aliases(tuple(app.config.fdlab_api_roots)).get(node.get("reftarget", ""))
    if target is None:
        return None
    domain = env.get_domain("py")
    return domain.resolve_xref(
        env, node["refdoc"], app.builder, node["reftype"], target, node, contnode
    )


def _generate(app: Sphinx, config: Config) -> None:
    srcdir = Path(app.srcdir)
    _write_api(srcdir, list(config.fdlab_api_roots))
    _write_course(srcdir)
    _prune_gallery(srcdir)


def setup(app: Sphinx) -> dict[str, object]:
    """Register the extension's configuration value, event handlers and directives."""
    app.add_config_value("fdlab_api_roots", ["fdlab"], "env")
    app.connect("config-inited", _generate)
    app.connect("missing-reference", _resolve_alias)
    app.connect("autodoc-process-docstring", _escape_docstring, priority=100)
    app.add_directive("fdlab-cli", CliDirective)
    app.add_directive("fdlab-table3", Table3Directive)
    app.add_directive("fdlab-exercises", ExercisesDirective)
    app.add_directive("fdlab-outcomes", OutcomesDirective)
    app.add_directive("fdlab-extras", ExtrasDirective)
    app.add_directive("fdlab-code", CodeDirective)
    return {"version": "1", "parallel_read_safe": True, "parallel_write_safe": True}
