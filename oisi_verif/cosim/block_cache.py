"""Where the compiled execution's generated blocks live: the cache directory, the digest
of the package's kernel sources, and importing a generated module (:mod:`.compiled`).

The source of a tick's blocks is written under a hash of itself, of the package's kernel
sources and of the files that define the kernels it calls, and numba caches its machine
code there (``cache=True``): editing a kernel gives new blocks."""

from __future__ import annotations

import hashlib
import importlib.util
import os
import shutil
import sys
import tempfile
import time
from collections.abc import Sequence
from pathlib import Path

__all__ = ["cache_dir", "load_module", "digest_dir"]


def cache_dir() -> Path:
    """Where generated blocks are written: ``$OISI_VERIF_CACHE_DIR``, else
    ``$XDG_CACHE_HOME/oisi-verif`` (``~/.cache/oisi-verif``), else a temporary directory."""
    env = os.environ.get("OISI_VERIF_CACHE_DIR")
    if env:
        base = Path(env)
    else:
        base = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "oisi-verif"
    d = base / "compiled"
    try:
        d.mkdir(parents=True, exist_ok=True)
        probe = d / ".probe"
        probe.write_text("")
        probe.unlink()
    except OSError:
        d = Path(tempfile.gettempdir()) / "oisi-verif-compiled"
        d.mkdir(parents=True, exist_ok=True)
    return d


_DIGEST: list[str] = []


def _kernels_digest() -> str:
    if not _DIGEST:
        from .._kernel_cache import sources_digest

        _DIGEST.append(sources_digest())
    return _DIGEST[0]


def _digest_dir() -> Path:
    """``cache_dir()/<kernel sources digest>``; directories of other digests (older
    package sources) are removed once they have not been used for a day."""
    base = cache_dir()
    d = base / _kernels_digest()[:16]
    if not d.exists():
        d.mkdir(parents=True, exist_ok=True)
        for old in base.iterdir():
            try:
                if (
                    old.is_dir()
                    and old != d
                    and old.name != "__pycache__"
                    and time.time() - old.stat().st_mtime > 86400.0
                ):
                    shutil.rmtree(old, ignore_errors=True)
            except OSError:
                pass
    return d


def _load_module(source: str, files: Sequence[str] = ()):
    """Import the generated ``source`` from the cache directory. Its name hashes the
    source, the package's kernel sources and the ``files`` that define the kernels it
    calls: numba's cache of the blocks holds the kernels' machine code, so that editing
    a kernel must give new blocks."""
    h = hashlib.sha256((_kernels_digest() + source).encode())
    for f in sorted(set(files)):
        try:
            h.update(Path(f).read_bytes())
        except OSError:
            h.update(f.encode())
    tag = h.hexdigest()[:20]
    name = f"oisi_compiled_{tag}"
    if name in sys.modules:
        return sys.modules[name]
    path = _digest_dir() / f"{name}.py"
    if not path.exists() or path.read_text() != source:
        tmp = path.with_suffix(f".{os.getpid()}.tmp")
        tmp.write_text(source)
        tmp.replace(path)
    spec = importlib.util.spec_from_file_location(name, path)
    assert spec is not None and spec.loader is not None  # a .py file always has both
    mod = importlib.util.module_from_spec(spec)
    sys.modules[name] = mod
    spec.loader.exec_module(mod)
    return mod


digest_dir = _digest_dir
load_module = _load_module
