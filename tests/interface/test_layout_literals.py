"""No literal array position above 3 in the contact model's kernels (issue 20).

Every packed array of ``oisi_verif/interface/contact*.py`` is addressed through the named
layouts of :mod:`oisi_verif.interface.contact_layout` (and the ``RG_*`` / ``PL_*`` / ``CU``
/ ``IN`` / ``OUT`` declarations next to their builders): a subscript whose index, slice
bound or tuple element is an integer literal above 3, or arithmetic containing one
(``S.R + 9``), is a position written by hand and fails this test. Components 0..2 of a
3-vector (and ``3 * i + j`` of a 3 x 3 block) are inherent and allowed.
"""

from __future__ import annotations

import ast
from pathlib import Path

import oisi_verif.interface as interface_pkg

LIMIT = 3
FILES = sorted(Path(interface_pkg.__file__).parent.glob("contact*.py"))


def _literals(node: ast.AST) -> list[int]:
    """Integer literals > LIMIT in an index expression, through the parts an index is
    made of (tuples, slices, arithmetic, conditional expressions); a nested subscript or
    call is an index of its own (a nested subscript is checked where it stands)."""
    if isinstance(node, ast.Constant):
        v = node.value
        return [v] if isinstance(v, int) and not isinstance(v, bool) and v > LIMIT else []
    if isinstance(node, ast.Tuple):
        return [x for e in node.elts for x in _literals(e)]
    if isinstance(node, ast.Slice):
        return [
            x for e in (node.lower, node.upper, node.step) if e is not None for x in _literals(e)
        ]
    if isinstance(node, ast.BinOp):
        return _literals(node.left) + _literals(node.right)
    if isinstance(node, ast.UnaryOp):
        return _literals(node.operand)
    if isinstance(node, ast.IfExp):
        return _literals(node.body) + _literals(node.orelse)
    return []


def literal_indices(source: str, name: str = "<string>") -> list[str]:
    """``name:line: expr`` for every subscript of ``source`` indexed by a literal > 3."""
    out = []
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Subscript) and _literals(node.slice):
            out.append(f"{name}:{node.lineno}: {ast.unparse(node)}")
    return sorted(out, key=lambda s: (s.split(":")[0], int(s.split(":")[1])))


def test_the_checker_catches_literal_positions():
    bad = literal_indices("a[4]\na[S.R + 9]\na[0, 6]\na[S.R:S.R + 9]\na[-5]\na[i, 2 * 4 + j]\n")
    assert [b.split(":")[1] for b in bad] == ["1", "2", "3", "4", "5", "6"], bad
    ok = literal_indices(
        "a[2]\na[S.R:S.R_END]\na[S.R:S.R + MAT3]\na[3 * i + j]\n"
        "a[0, G.CX]\na[:3]\nb[c[1]]\nx = 9\nf(9)\n"
    )
    assert ok == [], ok


def test_no_literal_index_above_3_in_the_contact_model():
    assert len(FILES) >= 5, FILES
    bad = [b for f in FILES for b in literal_indices(f.read_text(), f.name)]
    assert not bad, f"{len(bad)} literal indices > {LIMIT}:\n  " + "\n  ".join(bad)
