"""Dependency graphs of a system: algebraic loops, stepping order, output-update order.

Two graphs are built from the connections and the units' direct feed-through:

- the *variable graph*: ``(unit, output) -> (unit', input)`` for each connection and
  ``(unit, input) -> (unit, output)`` for each declared feed-through. A cycle in it is an
  algebraic loop (reported with the units and variables that form it).
- the *unit graph*: ``unit -> unit'`` for each connection. Its topological order (with
  feedback cycles broken deterministically, preferring edges that end in a feed-through
  input) is the Gauss-Seidel stepping order.

Tarjan's strongly-connected-components algorithm (iterative) is used for both.
"""

from __future__ import annotations

from collections.abc import Hashable, Iterable, Mapping, Sequence
from typing import TypeVar

Node = TypeVar("Node", bound=Hashable)


def strongly_connected_components(
    nodes: Sequence[Node], edges: Mapping[Node, list[Node]]
) -> list[list[Node]]:
    """Tarjan's SCCs, iteratively; components come in *reverse* topological order."""
    index: dict[Node, int] = {}
    low: dict[Node, int] = {}
    on_stack: set[Node] = set()
    stack: list[Node] = []
    out: list[list[Node]] = []
    counter = 0
    for root in nodes:
        if root in index:
            continue
        work = [(root, iter(edges.get(root, ())))]
        index[root] = low[root] = counter
        counter += 1
        stack.append(root)
        on_stack.add(root)
        while work:
            node, it = work[-1]
            advanced = False
            for nxt in it:
                if nxt not in index:
                    index[nxt] = low[nxt] = counter
                    counter += 1
                    stack.append(nxt)
                    on_stack.add(nxt)
                    work.append((nxt, iter(edges.get(nxt, ()))))
                    advanced = True
                    break
                if nxt in on_stack:
                    low[node] = min(low[node], index[nxt])
            if advanced:
                continue
            work.pop()
            if work:
                parent = work[-1][0]
                low[parent] = min(low[parent], low[node])
            if low[node] == index[node]:
                comp = []
                while True:
                    w = stack.pop()
                    on_stack.discard(w)
                    comp.append(w)
                    if w == node:
                        break
                out.append(comp)
    return out


def find_cycle(component: Sequence[Node], edges: Mapping[Node, list[Node]]) -> list[Node]:
    """One simple cycle inside a strongly connected component (for error messages)."""
    members = set(component)
    start = component[0]
    path = [start]
    seen = {start: 0}
    node = start
    while True:
        nxt = next(n for n in edges.get(node, ()) if n in members)
        if nxt in seen:
            return path[seen[nxt] :] + [nxt]
        seen[nxt] = len(path)
        path.append(nxt)
        node = nxt


def topological_order(nodes: Sequence[Node], edges: Mapping[Node, list[Node]]) -> list[Node]:
    """Kahn's algorithm; ties broken by the order of ``nodes``; cycles broken by that order too."""
    rank = {n: i for i, n in enumerate(nodes)}
    indeg = {n: 0 for n in nodes}
    for n in nodes:
        for m in edges.get(n, ()):
            if m in indeg:
                indeg[m] += 1
    order: list[Node] = []
    done: set[Node] = set()
    while len(order) < len(nodes):
        ready = [n for n in nodes if n not in done and indeg[n] == 0]
        if not ready:
            # a cycle: take the earliest-declared remaining node
            ready = [min((n for n in nodes if n not in done), key=rank.__getitem__)]
        n = ready[0]
        order.append(n)
        done.add(n)
        for m in edges.get(n, ()):
            if m in indeg:
                indeg[m] -= 1
    return order


def stepping_order(
    units: Sequence[str], soft: Iterable[tuple[str, str]], hard: Iterable[tuple[str, str]]
) -> list[str]:
    """Gauss-Seidel order of units.

    ``hard`` edges (producer -> consumer whose input feeds an output directly) must be
    respected; ``soft`` edges (any other connection) are respected where no feedback
    cycle forbids it. Strongly connected groups of units keep their declaration order
    except where a hard edge says otherwise.
    """
    all_edges: dict[str, list[str]] = {u: [] for u in units}
    hard_edges: dict[str, list[str]] = {u: [] for u in units}
    for a, b in list(soft) + list(hard):
        if a != b and b not in all_edges[a]:
            all_edges[a].append(b)
    for a, b in hard:
        if a != b and b not in hard_edges[a]:
            hard_edges[a].append(b)
    rank = {u: i for i, u in enumerate(units)}
    comps = strongly_connected_components(list(units), all_edges)[::-1]
    order: list[str] = []
    for comp in comps:
        members = sorted(comp, key=rank.__getitem__)
        sub = {u: [v for v in hard_edges[u] if v in comp] for u in members}
        order.extend(topological_order(members, sub))
    return order
