"""Line count of ``vbi_exudyn/specs`` + ``vbi_exudyn/engine`` (issue 12 goal: <= 5,500), now and at a
git reference, side by side.

``lines`` counts every line of the .py files; ``code`` leaves out blank lines, comment lines and
docstrings (the lines a reader must understand).

    python benchmarks/line_count.py [--ref 8fc5465]
"""
import argparse
import ast
import io
import os
import subprocess
import sys
import tokenize

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DIRS = ("vbi_exudyn/specs", "vbi_exudyn/engine")


def count(source: str):
    """(all lines, code lines) of one module's source."""
    lines = source.splitlines()
    skip = set()
    try:
        tree = ast.parse(source)
    except SyntaxError:
        return len(lines), len(lines)
    for node in ast.walk(tree):
        body = getattr(node, "body", None)
        if isinstance(body, list) and body and isinstance(body[0], ast.Expr) \
                and isinstance(getattr(body[0], "value", None), ast.Constant) and isinstance(body[0].value.value, str):
            skip.update(range(body[0].lineno, body[0].end_lineno + 1))
    comment = set()
    for tok in tokenize.generate_tokens(io.StringIO(source).readline):
        if tok.type == tokenize.COMMENT and lines[tok.start[0] - 1].strip().startswith("#"):
            comment.add(tok.start[0])
    code = sum(1 for i, ln in enumerate(lines, 1) if ln.strip() and i not in skip and i not in comment)
    return len(lines), code


def files_now():
    for d in DIRS:
        for dirpath, _, names in os.walk(os.path.join(ROOT, d)):
            for n in sorted(names):
                if n.endswith(".py"):
                    with open(os.path.join(dirpath, n), encoding="utf-8") as f:
                        yield os.path.relpath(os.path.join(dirpath, n), ROOT), f.read()


def files_at(ref):
    out = subprocess.run(["git", "-C", ROOT, "ls-tree", "-r", "--name-only", ref, *DIRS], capture_output=True,
                         text=True, check=True).stdout.split()
    for path in out:
        if path.endswith(".py"):
            yield path, subprocess.run(["git", "-C", ROOT, "show", f"{ref}:{path}"], capture_output=True, text=True,
                                       check=True).stdout


def total(files):
    a = c = n = 0
    for _, src in files:
        x, y = count(src)
        a, c, n = a + x, c + y, n + 1
    return n, a, c


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--ref", default="8fc5465", help="git reference to compare with (default: before issue 12)")
    args = ap.parse_args(argv)
    rows = [("now", total(files_now()))]
    try:
        rows.append((args.ref, total(files_at(args.ref))))
    except (subprocess.CalledProcessError, FileNotFoundError) as e:
        print(f"(no git reference {args.ref}: {e})", file=sys.stderr)
    print(f"{'':10s} {'files':>6s} {'lines':>7s} {'code':>7s}   (specs + engine; goal <= 5,500)")
    for name, (n, a, c) in rows:
        print(f"{name:10s} {n:6d} {a:7d} {c:7d}")


if __name__ == "__main__":
    main()
