"""Sphinx extension: fdlab's cross-references resolve as Python would resolve the names.

fdlab's docstrings name things the way the code uses them: by any public name
(``fdlab.simulate``, ``fdlab.estimation.DriveEstimator``) or, inside a module, by the short
name the module imports or defines (``:class:`DriveLog``` in ``fdlab.data``). The API
reference documents each object once, where it is defined (see ``fdlab_sphinx``), so
Sphinx alone finds neither. On ``missing-reference`` this extension tries, in order, the
name as written, then under the referring class and module, each through the public
aliases; a ``Class.attribute`` that has no page of its own links to its class.

Module-level data (an array, a mapping) would otherwise show its type's docstring
(``numpy.ndarray``'s, with references to numpy's glossary): those lines are dropped.
"""

from __future__ import annotations

import functools
from collections.abc import Iterator

from fdlab_sphinx import api_aliases
from sphinx.application import Sphinx

# the attribute-like roles: a member without its own page links to its owner
_MEMBER_ROLES = {"attr", "meth", "obj", "data"}


@functools.cache
def _aliases(roots: tuple[str, ...]) -> dict[str, str]:
    return api_aliases(list(roots))


def _candidates(node) -> Iterator[str]:
    """Yield the full names a reference may mean, most specific context first."""
    target = node.get("reftarget", "").lstrip("~.")
    module, cls = node.get("py:module"), node.get("py:class")
    if module and cls:
        yield f"{module}.{cls}.{target}"
    if module:
        yield f"{module}.{target}"
    yield target


def _resolve(app: Sphinx, env, node, contnode):
    if node.get("refdomain") != "py":
        return None
    aliases = _aliases(tuple(app.config.fdlab_api_roots))
    domain = env.get_domain("py")

    def attempt(name: str, reftype: str):
        for full in (aliases.get(name), name):
            if full is not None:
                found = domain.resolve_xref(
                    env, node["refdoc"], app.builder, reftype, full, node, contnode
                )
                if found is not None:
                    return found
        return None

    for name in _candidates(node):
        found = attempt(name, node["reftype"])
        if found is None and node["reftype"] in _MEMBER_ROLES | {"class", "func"}:
            found = attempt(name, "obj")
        if found is None and node["reftype"] in _MEMBER_ROLES and "." in name:
            found = attempt(name.rsplit(".", 1)[0], "class")
        if found is not None:
            return found
    # last: a name unique among the documented objects (a docstring may name a function of
    # another module by its short name, as the prose around it does)
    node["refspecific"] = True
    target = node["reftarget"]
    found = domain.resolve_xref(
        env, node["refdoc"], app.builder, node["reftype"], target, node, contnode
    )
    if found is None and node["reftype"] in _MEMBER_ROLES and "." in target:
        owner = target.rsplit(".", 1)[0]
        found = domain.resolve_xref(
            env, node["refdoc"], app.builder, "class", owner, node, contnode
        )
    return found


def _drop_type_docstring(_app, what, _name, obj, _options, lines: list[str]) -> None:
    if what in {"data", "attribute"} and lines and lines[0].startswith(f"{type(obj).__name__}("):
        lines[:] = []


def setup(app: Sphinx) -> dict[str, object]:
    """Register the reference resolver and the data-docstring filter."""
    app.setup_extension("fdlab_sphinx")
    app.connect("missing-reference", _resolve)
    app.connect("autodoc-process-docstring", _drop_type_docstring, priority=50)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
