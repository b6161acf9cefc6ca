"""Numba cache files are dropped when a kernel source changes (oisi_verif._kernel_cache)."""

from oisi_verif import _kernel_cache


def test_a_changed_kernel_source_drops_the_cache_files(tmp_path, monkeypatch):
    root = tmp_path / "pkg"
    (root / "__pycache__").mkdir(parents=True)
    src = root / "k.py"
    src.write_text("from numba import njit\n@njit(cache=True)\ndef f(x):\n    return x\n")
    (root / "plain.py").write_text("x = 1\n")
    monkeypatch.setattr(_kernel_cache, "_ROOT", root)
    assert _kernel_cache.refresh() is True            # first time: stamp written
    cached = root / "__pycache__" / "k.f-3.py311.nbi"
    cached.write_text("index")
    assert _kernel_cache.refresh() is False and cached.exists()   # unchanged sources
    (root / "plain.py").write_text("x = 2\n")           # a file without kernels
    assert _kernel_cache.refresh() is False and cached.exists()
    src.write_text(src.read_text() + "\n# edited\n")    # a kernel file changed
    assert _kernel_cache.refresh() is True and not cached.exists()
