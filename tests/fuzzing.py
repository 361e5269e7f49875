"""Seeded generators of damaged inputs for the fuzz tests (tests/test_fuzz.py).

A mutation is one change to a valid document (a campaign config or a DNS case): a value
replaced by a number at or beyond the edge of any sensible range, by another type or by a
hostile string; a list emptied or an entry duplicated; a key dropped, renamed to a hostile name,
added where none is known, or a section moved under another. Each carries the keys it touched,
so a refusal can be checked for naming one of them. ``mutations(doc, seed, n)`` gives the same
list for the same seed: a failure is replayed from its seed and index.
"""

from __future__ import annotations

import copy
import math
import random
from collections.abc import Iterator, Mapping
from dataclasses import dataclass

BAD_NUMBERS = (-1, 0, -0.0, -1e-9, 1e-9, 1e-300, 1e300, -1e300, 2**63, 0.5, 7, 1e6,
               math.nan, math.inf, -math.inf)  # fmt: skip
OTHER_VALUES = (None, True, False, [], {}, "", "text", [1, 2], {"x": 1}, [[0.1]], "1e3")
HOSTILE_NAMES = ("", " ", "a b", "a/b", "../up", "..", ".", "\u00e9t\u00e9", "x\ny", "nul\x00",
                 "-flag", "*", "{mach}", "x" * 300, "1", "CON")  # fmt: skip
KINDS = ("number", "type", "string", "empty_list", "duplicate", "drop", "rename", "unknown",
         "move")  # fmt: skip


@dataclass(frozen=True)
class Mutation:
    """One change: what was done, where (the path of keys and list indices), and the keys a
    refusal may name (the path's keys, a new or moved key's name)."""

    kind: str
    path: tuple
    value: object
    names: tuple[str, ...]

    def __str__(self) -> str:
        where = ".".join(str(p) for p in self.path) or "<top>"
        return f"{self.kind} at {where}: {self.value!r}"


def _paths(node, prefix=()) -> Iterator[tuple]:
    """Every path to a value of a nested mapping / list document, containers included."""
    if isinstance(node, Mapping):
        for key, value in node.items():
            yield (*prefix, key)
            yield from _paths(value, (*prefix, key))
    elif isinstance(node, list):
        for i, value in enumerate(node):
            yield (*prefix, i)
            yield from _paths(value, (*prefix, i))


def _parent(doc, path):
    node = doc
    for p in path[:-1]:
        node = node[p]
    return node


def _names(path, *extra) -> tuple[str, ...]:
    return tuple(str(p) for p in path if isinstance(p, str)) + tuple(str(e) for e in extra)


def _dicts(doc) -> list[tuple]:
    out = [()] if isinstance(doc, dict) else []
    return out + [p for p in _paths(doc) if isinstance(_get(doc, p), dict)]


def _get(doc, path):
    node = doc
    for p in path:
        node = node[p]
    return node


def mutate(doc: Mapping, rng: random.Random) -> tuple[dict, Mutation]:
    """A copy of ``doc`` with one random change, and the change."""
    doc = copy.deepcopy(dict(doc))
    paths = list(_paths(doc))
    kind = rng.choice(KINDS)
    path = rng.choice(paths)
    parent, key = _parent(doc, path), path[-1]
    if kind in ("number", "type", "string"):
        pool = {"number": BAD_NUMBERS, "type": OTHER_VALUES, "string": HOSTILE_NAMES}[kind]
        value = copy.deepcopy(rng.choice(pool))
        parent[key] = value
        return doc, Mutation(kind, path, value, _names(path))
    lists = [p for p in paths if isinstance(_get(doc, p), list)]
    if kind in ("empty_list", "duplicate") and lists:
        path = rng.choice(lists)
        node = _get(doc, path)
        if kind == "empty_list" or not node:
            node.clear()
        else:
            node.append(copy.deepcopy(rng.choice(node)))
        return doc, Mutation(kind, path, None, _names(path))
    keyed = [p for p in paths if isinstance(p[-1], str)]
    path = rng.choice(keyed or paths)
    parent, key = _parent(doc, path), path[-1]
    if kind == "drop" and isinstance(parent, dict):
        del parent[key]
        return doc, Mutation(kind, path, None, _names(path))
    if kind == "rename" and isinstance(parent, dict):
        new = rng.choice(HOSTILE_NAMES)
        parent[new] = parent.pop(key)
        return doc, Mutation(kind, path, new, _names(path, new))
    where = rng.choice(_dicts(doc))
    target = _get(doc, where)
    if kind == "move" and isinstance(parent, dict) and where != path[:-1]:
        if not (len(where) >= len(path) and where[: len(path)] == path):
            target[key] = parent.pop(key)
            return doc, Mutation(kind, path, where, _names(path, *where))
    name = rng.choice(("unknown_key", "extra", "Mach", "reynold", "grid "))
    target[name] = rng.choice((1.0, "x", [1], {"a": 1}))
    return doc, Mutation("unknown", (*where, name), target[name], _names(where, name))


def mutations(doc: Mapping, seed: int, n: int) -> Iterator[tuple[int, dict, Mutation]]:
    """``n`` seeded mutations of ``doc``: (index, mutated copy, the change)."""
    rng = random.Random(seed)
    for i in range(n):
        mutated, change = mutate(doc, rng)
        yield i, mutated, change
