"""YAML for scenario files: plain data that remembers its lines, parsed with bounded effort.

``load_mapping`` composes the document, refuses graphs too deep or too large once their
aliases are expanded (a "billion laughs" file is 1 KB of text and 10^9 values), then builds
plain dicts and lists that carry their YAML lines. Every problem is a ``ScenarioError``
naming the file and, where known, the line. ``show`` renders a value for an error message
and stops as soon as it has enough characters, however large or shared the value is.
"""

from __future__ import annotations

import re
from collections.abc import Hashable
from typing import Any

import yaml

from vimiqp.errors import ScenarioError

__all__ = ["MAX_DEPTH", "MAX_VALUES", "load_mapping", "show"]

MAX_DEPTH = 32  # nested blocks and lists; a scenario needs 5
MAX_VALUES = 100_000  # values in the document once every alias is expanded


class _Map(dict[Any, Any]):
    """A YAML mapping that remembers the lines of its keys and values (1-based)."""

    line: int
    key_lines: dict[Any, int]
    value_lines: dict[Any, int]
    duplicates: list[tuple[Any, int]]


class _Seq(list[Any]):
    """A YAML sequence that remembers the line of each item (1-based)."""

    line: int
    item_lines: list[int]


class _LineLoader(yaml.SafeLoader):
    """SafeLoader that records node lines and reads ``1e-6`` as a float (YAML 1.2)."""


def _construct_map(loader: _LineLoader, node: yaml.MappingNode) -> _Map:
    loader.flatten_mapping(node)
    result = _Map()
    result.line, result.key_lines, result.value_lines = node.start_mark.line + 1, {}, {}
    result.duplicates = []
    for key_node, value_node in node.value:
        key = loader.construct_object(key_node, deep=True)
        if not isinstance(key, Hashable):
            raise yaml.constructor.ConstructorError(
                None, None, "a key must be a plain value, not a list or mapping",
                key_node.start_mark)
        if key in result:
            result.duplicates.append((key, key_node.start_mark.line + 1))
        result[key] = loader.construct_object(value_node, deep=True)
        result.key_lines[key] = key_node.start_mark.line + 1
        result.value_lines[key] = value_node.start_mark.line + 1
    return result


def _construct_seq(loader: _LineLoader, node: yaml.SequenceNode) -> _Seq:
    result = _Seq(loader.construct_object(item, deep=True) for item in node.value)
    result.line = node.start_mark.line + 1
    result.item_lines = [item.start_mark.line + 1 for item in node.value]
    return result


_LineLoader.add_constructor("tag:yaml.org,2002:map", _construct_map)
_LineLoader.add_constructor("tag:yaml.org,2002:seq", _construct_seq)
_LineLoader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"^[-+]?(?:[0-9][0-9_]*)(?:\.[0-9_]*)?[eE][-+]?[0-9]+$"),
    list("-+0123456789"),
)


def load_mapping(text: str, source: str, expected: str) -> dict[Any, Any] | None:
    """Parse YAML ``text``: None for an empty document, else the data (lines attached).

    ``expected`` describes the wanted top level in the error for a non-mapping."""
    loader = _LineLoader(text)
    try:
        node = loader.get_single_node()
        if node is None:
            return None
        _check_size(node, source)
        data = loader.construct_document(node)
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        raise _syntax_error(source, exc.problem or exc.context, mark) from None
    except yaml.YAMLError as exc:
        raise _syntax_error(source, str(exc), None) from None
    except RecursionError:
        raise ScenarioError(source, "<yaml>", f"nested more than {MAX_DEPTH} levels deep"
                            ) from None
    except (ValueError, OverflowError) as exc:  # e.g. ``!!float abc`` or a 5000-digit int
        raise ScenarioError(source, "<yaml>", f"a value cannot be read ({exc})") from None
    finally:
        loader.dispose()
    if not isinstance(data, dict):
        raise ScenarioError(source, "<file>", f"expected {expected} (got {show(data)})",
                            getattr(data, "line", 1))
    return data


def _syntax_error(source: str, problem: str | None, mark: Any) -> ScenarioError:
    line = mark.line + 1 if mark is not None else None
    return ScenarioError(source, "<yaml>", f"syntax error: {problem or 'invalid YAML'}", line)


def _check_size(root: yaml.Node, source: str) -> None:
    """Refuse node graphs nested deeper than MAX_DEPTH, holding more than MAX_VALUES
    values once aliases are expanded, or containing themselves through an alias."""
    expanded: dict[int, int] = {}  # id(node) -> values below it, aliases expanded
    active: set[int] = set()
    stack: list[tuple[yaml.Node, bool]] = [(root, False)]
    while stack:
        node, children_done = stack.pop()
        if children_done:
            active.discard(id(node))
            expanded[id(node)] = 1 + sum(expanded[id(c)] for c in _children(node))
            if expanded[id(node)] > MAX_VALUES:
                raise ScenarioError(source, "<yaml>", f"expands to more than {MAX_VALUES} "
                                    "values (aliases repeated inside aliases?)",
                                    node.start_mark.line + 1)
            continue
        if id(node) in expanded:
            continue
        if id(node) in active:
            raise ScenarioError(source, "<yaml>", "an alias refers to a value that contains "
                                "it", node.start_mark.line + 1)
        if len(active) >= MAX_DEPTH:
            raise ScenarioError(source, "<yaml>", f"nested more than {MAX_DEPTH} levels deep",
                                node.start_mark.line + 1)
        active.add(id(node))
        stack.append((node, True))
        stack.extend((child, False) for child in _children(node))


def _children(node: yaml.Node) -> list[yaml.Node]:
    if isinstance(node, yaml.SequenceNode):
        return list(node.value)
    if isinstance(node, yaml.MappingNode):
        return [n for pair in node.value for n in pair]
    return []


def show(value: Any, limit: int = 80) -> str:
    """A value as the user would write it in YAML, cut to ``limit`` characters.

    Rendering stops once ``limit`` characters exist, so its cost is bounded by ``limit``
    (and the nesting depth), not by the size of the value."""
    pieces: list[str] = []
    _render(value, pieces, [limit + 1])
    text = "".join(pieces)
    return text if len(text) <= limit else text[: limit - 3] + "..."


def _render(value: Any, pieces: list[str], budget: list[int]) -> None:
    """Append the text of ``value`` to ``pieces`` while ``budget[0]`` characters remain."""
    if budget[0] <= 0:
        return
    if isinstance(value, list | tuple):
        _render_items(value, pieces, budget, "[]", lambda item: ((item, None),))
    elif isinstance(value, dict):
        _render_items(list(value.items()), pieces, budget, "{}",
                      lambda item: ((item[0], ": "), (item[1], None)))
    else:
        text = _scalar(value)[: budget[0]]
        pieces.append(text)
        budget[0] -= len(text)


def _render_items(items: Any, pieces: list[str], budget: list[int], brackets: str,
                  parts: Any) -> None:
    _emit(brackets[0], pieces, budget)
    for k, item in enumerate(items):
        if budget[0] <= 0:
            return
        if k:
            _emit(", ", pieces, budget)
        for part, suffix in parts(item):
            _render(part, pieces, budget)
            if suffix:
                _emit(suffix, pieces, budget)
    _emit(brackets[1], pieces, budget)


def _emit(text: str, pieces: list[str], budget: list[int]) -> None:
    pieces.append(text)
    budget[0] -= len(text)


def _scalar(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if value is None:
        return "nothing"
    if isinstance(value, str):
        return repr(value[:200])
    if isinstance(value, int) and abs(value) > 10**40:
        return f"a whole number of about {int(value.bit_length() * 0.30103) + 1} digits"
    return str(value)
