"""Keep numba's on-disk kernel cache consistent with the sources.

Numba's cache (``@njit(cache=True)``) knows a compiled function by the source file that
defines it; a kernel that calls kernels defined in another file (the contact unit's step
calls the contact model's, every kernel calls :mod:`oisi_verif.linalg`) keeps its old
machine code when only that other file changes. Editing a kernel could then silently run
the previous version. On import, the package hashes the sources of its modules that
define compiled kernels; when the hash differs from the one the cache files were built
with, it removes the package's cache files so that every kernel is compiled afresh once.
About 5 ms per import; nothing happens on a read-only installation. With
``NUMBA_CACHE_DIR`` set, the same is done in that folder (one cache per developer or
worker, which keeps parallel edits of kernel files from invalidating each other's),
restricted to the subfolders numba keeps for this checkout's source directories, so
that other projects' caches and other checkouts sharing the folder are left alone; the
stamp there is named after this checkout's path.
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path

_ROOT = Path(__file__).resolve().parent
_UNRESOLVED = os.path.abspath(os.path.dirname(__file__))  # as numba sees it


def sources_digest() -> str:
    """SHA-256 over the paths and contents of the package modules that use numba."""
    h = hashlib.sha256()
    for p in sorted(_ROOT.rglob("*.py")):
        data = p.read_bytes()
        if b"njit" in data:
            h.update(str(p.relative_to(_ROOT)).encode())
            h.update(data)
    return h.hexdigest()


def _cache_root() -> Path:
    """Where numba keeps this package's cache files: beside the sources, or under
    ``NUMBA_CACHE_DIR`` when that is set (numba's own setting)."""
    env = os.environ.get("NUMBA_CACHE_DIR")
    return Path(env) if env else _ROOT


def _path_hash(path: str) -> str:
    return hashlib.sha1(path.encode()).hexdigest()


def _package_subfolders(root: Path) -> list[Path]:
    """The subfolders of ``NUMBA_CACHE_DIR`` that hold this checkout's cache files.

    Numba's ``_CacheLocator.get_suitable_cache_subpath`` (``numba.core.caching``, used by
    ``UserProvidedCacheLocator``) names the cache folder of a source file
    ``f"{basename(dir)}_{sha1(dir)}"``, ``dir`` being the absolute, unresolved directory
    of the file; both the resolved and the unresolved package path are covered, in case
    the checkout is reached through a symbolic link."""
    bases = {str(_ROOT)}
    if Path(_UNRESOLVED).resolve() == _ROOT:
        bases.add(_UNRESOLVED)
    rel = {p.parent.relative_to(_ROOT) for p in _ROOT.rglob("*.py")}
    dirs = sorted({os.path.normpath(os.path.join(b, r)) for b in bases for r in rel})
    return [root / f"{os.path.basename(d)}_{_path_hash(d)}" for d in dirs]


def refresh() -> bool:
    """Remove stale numba cache files (see the module docstring); True if it did."""
    root = _cache_root()
    if root != _ROOT:
        stamp = root / f"numba-kernels-{_path_hash(str(_ROOT))[:16]}.sha256"
        folders = _package_subfolders(root)
    else:
        stamp = _ROOT / "__pycache__" / "numba-kernels.sha256"
        folders = [_ROOT]
    try:
        digest = sources_digest()
        if stamp.exists() and stamp.read_text().strip() == digest:
            return False
        for folder in folders:
            for f in list(folder.rglob("*.nbi")) + list(folder.rglob("*.nbc")):
                f.unlink(missing_ok=True)
        stamp.parent.mkdir(parents=True, exist_ok=True)
        tmp = stamp.with_suffix(".tmp")
        tmp.write_text(digest)
        tmp.replace(stamp)
        return True
    except OSError:  # a read-only installation: its sources do not change
        return False
