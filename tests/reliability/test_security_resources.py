"""Security of the reader (no evaluation of deck text, ``#include`` of regular files only)
and the resource guard (a reserve that cannot fit is refused before any allocation)."""

from __future__ import annotations

import ast
import os
import platform
import re
import signal
import subprocess
import sys
import time
import tracemalloc
from pathlib import Path

import pytest

import radsph.deck
from radsph import resources
from radsph.deck import read_deck
from radsph.errors import DeckError

from .runtools import channel_deck, cli

DECK_PKG = Path(radsph.deck.__file__).parent
BUILTINS = {"eval", "exec", "compile", "__import__", "breakpoint", "input"}
METHODS = {"system", "popen", "literal_eval", "spawnl", "execv", "execvp"}
MODULES = {"pickle", "marshal", "shelve", "yaml", "importlib", "subprocess", "ast", "code",
           "codeop", "dill", "runpy"}


def _forbidden(tree) -> list[str]:
    hits = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Call):
            f = node.func
            if isinstance(f, ast.Name) and f.id in BUILTINS:
                hits.append(f"{node.lineno}: call of {f.id}")
            elif isinstance(f, ast.Attribute) and f.attr in METHODS:
                hits.append(f"{node.lineno}: call of {f.attr}")
        elif isinstance(node, (ast.Import, ast.ImportFrom)):
            names = [a.name for a in node.names] + [getattr(node, "module", None) or ""]
            if any(n.split(".")[0] in MODULES for n in names):
                hits.append(f"{node.lineno}: import of {names}")
    return hits


def test_the_deck_package_evaluates_nothing():
    hits = []
    for path in sorted(DECK_PKG.rglob("*.py")):
        hits += [f"{path.name}:{h}" for h in _forbidden(ast.parse(path.read_text()))]
    assert not hits, hits
    # the scan finds what it looks for
    assert _forbidden(ast.parse("import pickle\nx = eval(t)\nos.system(t)")) == [
        "1: import of ['pickle', '']", "2: call of eval", "3: call of system"]


def test_deck_text_that_looks_like_code_is_not_run(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    deck = channel_deck(tmp_path)
    text = deck.read_text()
    payload = "__import__('os').system('touch PWNED')"
    text = re.sub(r"(/SPH/RESERVE/1\n)\s*\d+", lambda m: m.group(1) + payload[:10], text)
    text = text.replace("/TITLE\n", "/TITLE\n" + payload + " ", 1)
    deck.write_text(text.replace("/END", f"/FUNCT/{payload}\n/END"))
    rc, _, err = cli(["check", str(deck)])
    assert rc == 2 and "/SPH/RESERVE/1" in err
    assert not (tmp_path / "PWNED").exists()


@pytest.mark.parametrize("kind", ["dev_zero", "folder", "fifo", "symlink_to_dev_zero"])
def test_include_of_a_non_regular_file_is_an_input_error(tmp_path, kind):
    target = {"dev_zero": "/dev/zero", "folder": str(tmp_path)}.get(kind)
    if kind == "fifo":
        target = str(tmp_path / "pipe")
        os.mkfifo(target)
    elif kind == "symlink_to_dev_zero":
        target = str(tmp_path / "link.inc")
        os.symlink("/dev/zero", target)
    deck = channel_deck(tmp_path / "d")
    text = deck.read_text().replace("/PART/1", f"#include {target}\n/PART/1", 1)
    deck.write_text(text)
    line = text.splitlines().index(f"#include {target}") + 1
    old = signal.signal(signal.SIGALRM, lambda *a: pytest.fail("the #include blocked"))
    signal.alarm(20)
    try:
        with pytest.raises(DeckError) as info:
            read_deck(deck)
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)
    msg = str(info.value)
    assert "not a regular file" in msg and f"{deck}:{line}" in msg and "#include" in msg


def test_a_reserve_that_cannot_fit_is_refused_fast_without_allocating(tmp_path):
    deck = channel_deck(tmp_path, reserve=9_999_999_999)
    text = deck.read_text()
    line = text.splitlines().index("9999999999") + 1
    tracemalloc.start()
    t0 = time.perf_counter()
    try:
        with pytest.raises(DeckError) as info:
            read_deck(deck)
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    assert time.perf_counter() - t0 < 10.0
    assert peak < 50 * 2**20, f"{peak} bytes allocated"
    msg = str(info.value)
    assert f"{deck}:{line}, columns 1-10: /SPH/RESERVE/1, field 'Np': not enough memory" in msg
    assert "available" in msg
    rc, _, err = cli(["check", str(deck)])
    assert rc == 2 and "not enough memory" in err


def test_guard_uses_the_available_memory(tmp_path, monkeypatch):
    deck = channel_deck(tmp_path, reserve=200)
    read_deck(deck)  # fits in this machine
    monkeypatch.setenv("RADSPH_MEMORY_LIMIT", "100K")
    with pytest.raises(DeckError, match=r"/SPH/RESERVE/1.*not enough memory for 296 particle"):
        read_deck(deck)


def test_estimate_of_a_huge_reserve():
    per_row = resources.bytes_per_particle() + 240 * 4 * 2
    assert resources.estimate_bytes(10**12) == 10**12 * per_row
    assert resources.bytes_per_particle() > 500
    assert resources.memory_shortfall(10**12) is not None or resources.available_bytes() is None
    assert resources.memory_shortfall(10) is None


def test_meminfo_is_read():
    if not os.path.exists("/proc/meminfo"):
        pytest.skip("no /proc/meminfo")
    avail = resources.available_bytes()
    assert avail is not None and avail > 0


_FRAGMENT = r"""
import sys
import numpy as np
from radsph.resources import give_back_freed_arrays

def rss_kb():
    for line in open("/proc/self/status"):
        if line.startswith("VmRSS:"):
            return int(line.split()[1])

if sys.argv[1] == "fixed":
    assert give_back_freed_arrays()
# a freed mapped block raises glibc's own threshold (to 8 MB here); then blocks of 4 MB,
# every other one freed: heap holes that stay resident unless each block is mapped apart
big = np.ones(1 << 20)
del big
blocks = [np.ones(1 << 19) for _ in range(60)]
before = rss_kb()
del blocks[::2]
print(before - rss_kb())
"""


@pytest.mark.skipif(not Path("/proc/self/status").exists() or platform.libc_ver()[0] != "glibc",
                    reason="glibc on Linux only")
def test_freed_arrays_are_given_back_to_the_system(tmp_path):
    """With the fixed mapping threshold (radsph.resources.give_back_freed_arrays, set by
    every Simulation) freeing half of sixty 4 MB arrays returns their 120 MB at once."""
    script = tmp_path / "fragment.py"
    script.write_text(_FRAGMENT)
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path))
    out = subprocess.run([sys.executable, str(script), "fixed"], capture_output=True,
                         text=True, env=env, timeout=120)
    assert out.returncode == 0, out.stderr
    assert int(out.stdout.split()[-1]) > 100_000      # kB given back
