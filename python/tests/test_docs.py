"""docs/python.md shows what the example prints: its transcript, run again
without matplotlib, line for line (a "..." line stands for lines left out;
the seconds a grid took may differ)."""

import re
import subprocess
import sys

from conftest import ROOT

DOC = ROOT / "docs" / "python.md"
EXAMPLE = ROOT / "python" / "examples" / "cost_map.py"
COMMAND = "$ python python/examples/cost_map.py"


def documented_transcript():
    """The lines the page shows after the example's command without
    matplotlib, up to the next command."""
    lines = [l.strip() for l in DOC.read_text().splitlines()]
    start = next(i for i, l in enumerate(lines) if l.startswith(COMMAND) and "without" in l)
    out = []
    for l in lines[start + 1:]:
        if l.startswith("$ ") or l.startswith("```"):
            break
        out.append(l)
    return out


def run_without_matplotlib():
    # A None entry in sys.modules makes `import matplotlib` fail.
    code = (
        "import runpy, sys; sys.modules['matplotlib'] = None; "
        f"runpy.run_path({str(EXAMPLE)!r}, run_name='__main__')"
    )
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT)
    assert p.returncode == 0, p.stderr
    return [l.strip() for l in p.stdout.splitlines()]


def timeless(line):
    return re.sub(r"in [0-9.]+ s$", "in N s", line)


def test_the_example_prints_what_docs_python_md_shows():
    shown = documented_transcript()
    got = [timeless(l) for l in run_without_matplotlib()]
    assert len(shown) > 5, shown
    # Each shown line, in order; "..." skips lines of the run.
    at = 0
    for want in shown:
        if want == "...":
            continue
        want = timeless(want)
        assert want in got[at:], (
            f"docs/python.md shows {want!r}; `python {EXAMPLE.relative_to(ROOT)}` "
            f"(without matplotlib) prints instead:\n" + "\n".join(got)
        )
        at = got.index(want, at) + 1
