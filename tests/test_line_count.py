"""benchmarks/line_count.py: the issue-12 size measure (all lines / code lines of specs + engine)."""
import importlib.util
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _mod():
    spec = importlib.util.spec_from_file_location("line_count", ROOT / "benchmarks" / "line_count.py")
    m = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(m)
    return m


def test_code_lines_leave_out_docstrings_comments_and_blanks():
    src = '"""Module\ndoc."""\n# a comment\nimport os\n\n\ndef f(x):\n    """Doc."""\n    return x  # trailing\n'
    # hand count: 9 lines; code = import, def, return
    assert _mod().count(src) == (9, 3)


def test_script_prints_the_current_tree():
    out = subprocess.run([sys.executable, str(ROOT / "benchmarks" / "line_count.py"), "--ref", "HEAD"],
                         capture_output=True, text=True, check=True).stdout
    rows = [ln.split() for ln in out.splitlines()[1:]]
    assert rows[0][0] == "now" and int(rows[0][2]) > int(rows[0][3]) > 1000
