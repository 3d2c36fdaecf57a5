"""Progress: live bar on a terminal only; plain lines through a pipe."""

import io
import os
import subprocess
import sys
import textwrap

import fakesim

from radsph.output.progress import Progress

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = textwrap.dedent(f"""
    import sys, tempfile
    sys.path.insert(0, {HERE!r})
    import fakesim
    d = tempfile.mkdtemp()
    fakesim.run(fakesim.make_model(), d, n_cycles=12)
""")


def test_no_bar_through_a_pipe():
    p = subprocess.run([sys.executable, "-c", SCRIPT], stdout=subprocess.PIPE,
                       stderr=subprocess.PIPE, timeout=120)
    assert p.returncode == 0, p.stderr.decode()
    out = p.stdout.decode()
    assert "\r" not in out and "\x1b" not in out and "[#" not in out and "[." not in out
    assert "cyc/s" not in out
    lines = out.splitlines()
    assert [ln.split()[1] for ln in lines if ln.startswith(" NC=")] == ["0", "5", "10"]
    assert lines[-1] == "NORMAL TERMINATION"


def test_bar_on_a_terminal():
    import pty

    master, slave = pty.openpty()
    p = subprocess.Popen([sys.executable, "-c", SCRIPT], stdout=slave,
                         stderr=subprocess.PIPE)
    os.close(slave)
    chunks = []
    while True:
        try:
            b = os.read(master, 4096)
        except OSError:
            break
        if not b:
            break
        chunks.append(b)
    p.wait(timeout=120)
    os.close(master)
    out = b"".join(chunks).decode()
    assert p.returncode == 0
    assert "\r[" in out and "cyc/s" in out and "left" in out
    assert " NC=" not in out
    assert "NORMAL TERMINATION" in out


def test_quiet_and_bar_text():
    s = io.StringIO()
    sim = fakesim.make_sim(fakesim.make_model())
    pr = Progress(1.0, 5, stream=s, quiet=True)
    pr.update(sim, force=True)
    pr.close(sim, "NORMAL TERMINATION")
    assert s.getvalue() == ""
    pr = Progress(2.0, 5, stream=s, tty=True)
    sim.time = 0.5
    text = pr.bar_text(0.5, 10)
    assert text.startswith("[#####...............]  25.0%") and "t = 5.000E-01 / 2.000E+00" in text
