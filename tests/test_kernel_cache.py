"""Numba cache files are dropped when a kernel source changes (oisi_verif._kernel_cache)."""

from oisi_verif import _kernel_cache


def test_a_changed_kernel_source_drops_the_cache_files(tmp_path, monkeypatch):
    root = tmp_path / "pkg"
    (root / "__pycache__").mkdir(parents=True)
    src = root / "k.py"
    src.write_text("from numba import njit\n@njit(cache=True)\ndef f(x):\n    return x\n")
    (root / "plain.py").write_text("x = 1\n")
    monkeypatch.setattr(_kernel_cache, "_ROOT", root)
    monkeypatch.delenv("NUMBA_CACHE_DIR", raising=False)
    assert _kernel_cache.refresh() is True  # first time: stamp written
    cached = root / "__pycache__" / "k.f-3.py311.nbi"
    cached.write_text("index")
    assert _kernel_cache.refresh() is False and cached.exists()  # unchanged sources
    (root / "plain.py").write_text("x = 2\n")  # a file without kernels
    assert _kernel_cache.refresh() is False and cached.exists()
    src.write_text(src.read_text() + "\n# edited\n")  # a kernel file changed
    assert _kernel_cache.refresh() is True and not cached.exists()


def _numba_subfolder(cache, src_dir):
    """The folder numba's UserProvidedCacheLocator uses for the sources in ``src_dir``."""
    from numba.core.caching import _CacheLocator

    return cache / _CacheLocator.get_suitable_cache_subpath(str(src_dir / "k.py"))


def _kernel_package(root):
    (root / "sub").mkdir(parents=True)
    src = root / "k.py"
    src.write_text("from numba import njit\n@njit(cache=True)\ndef f(x):\n    return x\n")
    (root / "sub" / "g.py").write_text("y = 1\n")
    return src


def test_with_numba_cache_dir_the_files_there_are_dropped(tmp_path, monkeypatch):
    root = tmp_path / "pkg"
    src = _kernel_package(root)
    cache = tmp_path / "cache"
    monkeypatch.setattr(_kernel_cache, "_ROOT", root)
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(cache))
    assert _kernel_cache.refresh() is True
    assert len(list(cache.glob("numba-kernels-*.sha256"))) == 1
    cached = _numba_subfolder(cache, root) / "k.f-3.py311.nbc"
    cached_sub = _numba_subfolder(cache, root / "sub") / "g.h-1.py311.nbi"
    for f in (cached, cached_sub):
        f.parent.mkdir(parents=True)
        f.write_text("code")
    assert _kernel_cache.refresh() is False and cached.exists()
    src.write_text(src.read_text() + "\n# edited\n")
    assert _kernel_cache.refresh() is True
    assert not cached.exists() and not cached_sub.exists()


def test_with_numba_cache_dir_foreign_caches_and_checkouts_are_left_alone(tmp_path, monkeypatch):
    cache = tmp_path / "cache"
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(cache))
    foreign = _numba_subfolder(cache, tmp_path / "other_project") / "m.f-2.py311.nbi"
    foreign.parent.mkdir(parents=True)
    foreign.write_text("index")
    a, b = tmp_path / "a" / "pkg", tmp_path / "b" / "pkg"
    src_a, _ = _kernel_package(a), _kernel_package(b)
    src_a.write_text(src_a.read_text() + "\n# checkout a differs\n")
    cached_b = _numba_subfolder(cache, b) / "k.f-3.py311.nbc"
    cached_b.parent.mkdir(parents=True)
    cached_b.write_text("code")
    monkeypatch.setattr(_kernel_cache, "_ROOT", b)
    assert _kernel_cache.refresh() is True  # b's first time: its files go
    assert not cached_b.exists() and foreign.exists()
    cached_b.write_text("code")
    monkeypatch.setattr(_kernel_cache, "_ROOT", a)
    assert _kernel_cache.refresh() is True  # a's first time: a's stamp
    assert foreign.exists() and cached_b.exists()
    monkeypatch.setattr(_kernel_cache, "_ROOT", b)
    assert _kernel_cache.refresh() is False and cached_b.exists()  # b's stamp kept
    monkeypatch.setattr(_kernel_cache, "_ROOT", a)
    assert _kernel_cache.refresh() is False
    assert foreign.exists()
