"""The documentation site: generated pages cover the code, the build is clean, a reader sees it.

The fast tests call the site's generators directly; the slow test builds the site with the
README's command (warnings are errors) and opens it in headless Chromium. Both need the
``docs`` extra (``pip install -e ".[docs]"``) and skip without it.
"""

from __future__ import annotations

import argparse
import importlib.util
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"

pytest.importorskip("sphinx", reason='the docs extra is not installed: pip install -e ".[docs]"')
pytest.importorskip("myst_nb", reason='the docs extra is not installed: pip install -e ".[docs]"')


def _load(name: str, path: Path):
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    assert spec.loader is not None
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module


ext = _load("fdlab_sphinx", DOCS / "_ext" / "fdlab_sphinx.py")
site = _load("check_site", DOCS / "check_site.py")
get_cache = pytest.importorskip("jupyter_cache").get_cache


def _conf_roots() -> list[str]:
    namespace: dict[str, object] = {"__file__": str(DOCS / "conf.py")}
    exec(compile((DOCS / "conf.py").read_text(), "conf.py", "exec"), namespace)
    return list(namespace["fdlab_api_roots"])  # type: ignore[arg-type]


def _entries(page: str) -> set[str]:
    """Names listed in a page's autosummary tables."""
    return set(re.findall(r"^   ([\w.]+)$", page, flags=re.M))


def test_every_public_name_has_a_reference_page() -> None:
    import fdlab

    pages = ext.api_pages(_conf_roots())
    top = pages["fdlab.rst"]
    for name in fdlab.__all__:
        obj = getattr(fdlab, name)
        if type(obj).__name__ == "module":
            assert f"fdlab.{name}.rst" in pages, name
            assert f"fdlab.{name}" in pages["index.rst"], name
        else:
            assert name in {e.rsplit(".", 1)[-1] for e in _entries(top)}, name
    # every module page lists exactly its module's __all__
    for rel, text in pages.items():
        if rel == "index.rst":
            continue
        module = __import__(rel.removesuffix(".rst"), fromlist=["_"])
        listed = {e.rsplit(".", 1)[-1] for e in _entries(text)}
        mods = {m.rsplit(".", 1)[-1] for m in re.findall(r":mod:`([\w.]+)`", text)}
        assert listed | mods == set(module.__all__), rel


def test_a_name_exported_twice_is_documented_once_where_it_is_defined() -> None:
    pages = ext.api_pages(["fdlab", "fdlab.params"])
    top, params_page = _entries(pages["fdlab.rst"]), _entries(pages["fdlab.params.rst"])
    for name in ("DriveParams", "PAPER"):  # a class, and an instance (deepest exporter)
        assert name in params_page and name not in top, name
        assert f"params.{name}" in top, name  # a link to that page


def test_cli_reference_has_every_sub_command_and_option() -> None:
    from fdlab import cli

    parser = cli.build_parser()
    text = "\n".join(ext.cli_rst(parser))
    subs = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    assert subs.choices, "no sub-commands"
    for name, sub in subs.choices.items():
        assert f"``fdlab {name}``" in text, name
        for action in sub._actions:
            for flag in action.option_strings:
                if flag not in ("-h", "--help"):
                    assert re.search(rf"``{re.escape(flag)}[ ,`]", text), (name, flag)


def test_table3_is_read_from_the_parameters() -> None:
    from fdlab import params

    rows = {sym: (value, unit) for sym, value, unit, _ in ext.table3_rows()}
    assert list(rows) == list(params.DRIVE_FIELDS + params.WEAR_FIELDS)
    for name in params.DRIVE_FIELDS:
        assert float(rows[name][0]) == getattr(params.PAPER, name), name
    for name in params.WEAR_FIELDS:
        assert float(rows[name][0]) == getattr(params.PAPER.wear, name), name
    assert rows["J1"][1] == "kg·m²"
    assert rows["c"][1] == "1/J"
    assert rows["b"][1] == "N·s/m"


def test_course_copy_takes_each_notebook_once_and_fixes_links() -> None:
    files = ext.course_files(ROOT)
    stems = [Path(f).stem for f in files if f != "index.rst"]
    assert len(stems) == len(set(stems)) >= 8
    for stem in stems:
        assert (ROOT / "notebooks" / f"{stem}.ipynb").exists(), stem
        if (ROOT / "notebooks" / f"{stem}.md").exists():
            assert f"{stem}.md" in files, "the jupytext text is preferred"
    for name, text in files.items():
        # links outside notebooks/ go to the repository; only the site's own badge is local
        assert not re.search(r"\]\(\.\./(?!_static/)", text), name
        assert ext.COLAB_BADGE not in text, name  # the badge image ships with the site
    for stem in stems:
        assert f"   {stem}" in files["index.rst"]


def test_markdown_links_are_rewritten() -> None:
    stems = {"01-model": "01-model.md"}
    text = "[next](01-model.ipynb#goals) [ex](../exercises/01/) ![b](x.png) [w](https://a.b)"
    fixed = ext._fix_markdown(text, stems, "https://example.org/fdlab")
    assert "[next](01-model.md#goals)" in fixed
    assert "[ex](https://example.org/fdlab/tree/main/exercises/01/)" in fixed
    assert "![b](x.png)" in fixed and "[w](https://a.b)" in fixed
    assert "`exercises/01/`" in ext._fix_markdown(text, stems, None)
    badge = f"[![Open In Colab]({ext.COLAB_BADGE})](https://colab.example/01-model.ipynb)"
    assert ext._fix_markdown(badge, stems, None) == (
        f"[![Open In Colab]({ext.LOCAL_BADGE})](https://colab.example/01-model.ipynb)"
    )


def test_every_notebook_states_learning_goals() -> None:
    goals = ext.learning_goals(ROOT)
    assert len(goals) >= 8
    for stem, items in goals.items():
        assert items, stem


def test_default_pages_are_home_and_a_course_page(tmp_path: Path) -> None:
    (tmp_path / "course").mkdir()
    for name in ("00-index.html", "01-model.html", "02-life.html", "index.html"):
        (tmp_path / "course" / name).write_text("")
    assert site.default_pages(tmp_path) == ["index.html", "course/01-model.html"]


@pytest.fixture(scope="session")
def built_site(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("site") / "html"
    env = {**os.environ, "MPLBACKEND": "Agg"}
    cmd = [sys.executable, "-m", "sphinx", "-W", "--keep-going", "-q", "-b", "html"]
    proc = subprocess.run(
        [*cmd, "docs", str(out)], cwd=ROOT, env=env, capture_output=True, text=True
    )
    assert proc.returncode == 0, proc.stderr[-4000:]
    return out


def _created(record):
    return record.created


@pytest.mark.slow
def test_docs_build_is_clean_and_complete(built_site: Path) -> None:
    import fdlab

    generated = {p.name for p in (built_site / "api" / "generated").glob("*.html")}
    for name in fdlab.__all__:
        module_page = (built_site / "api" / f"fdlab.{name}.html").is_file()
        assert module_page or any(g.endswith(f".{name}.html") for g in generated), name
    stems = [Path(f).stem for f in ext.course_files(ROOT) if f != "index.rst"]
    cache = get_cache(DOCS / "_build" / ".jupyter_cache")  # where the build executed them
    latest = {Path(r.uri).stem: r.pk for r in sorted(cache.list_cache_records(), key=_created)}
    figures = 0
    for stem in stems:
        html = (built_site / "course" / f"{stem}.html").read_text(encoding="utf-8")
        shown = len(re.findall(r"<img[^>]+src=\"[^\"]*_images/(?!colab-badge)", html))
        nb = cache.get_cache_bundle(latest[stem]).nb
        made = sum(
            "image/png" in out.get("data", {})
            for cell in nb.cells
            for out in cell.get("outputs", [])
        )
        assert shown == made, (stem, shown, made)  # every figure the notebook draws is shown
        figures += shown
    assert figures > 0
    for page in ("model", "symbols", "teacher", "install", "cli", "changelog"):
        assert (built_site / f"{page}.html").is_file(), page
    assert len(list((built_site / "auto_examples").glob("plot_*.html"))) == 5


@pytest.mark.slow
def test_site_reads_clean_in_chromium(built_site: Path) -> None:
    chromium = site.find_chromium()
    if chromium is None:
        pytest.skip("no Chromium on this machine (Debian: apt-get install -y chromium)")
    shots = built_site.parent / "screenshots"
    reports = site.check_pages(built_site, site.default_pages(built_site), shots, chromium)
    assert [r.path for r in reports][1].startswith("course/")
    for r in reports:
        assert r.ok, r.to_dict()
        assert Path(r.screenshot).stat().st_size > 10_000, r.path
    assert reports[1].images > 0
