#!/usr/bin/env python3
"""Refreshes the ```console transcripts of a Markdown file (docs/guide.md,
README.md) from the built binary, keeping the `...` elisions where the old
transcript had them. For the maintainer after an intended output change;
`tests/guide.rs` then holds the page to the tool. Review the diff.

    python3 scripts/update-transcripts.py docs/guide.md [target/release/takeoff] [LINE ...]

With LINE numbers, only the blocks whose `$ takeoff` command is on those
lines are refreshed.
"""
import difflib, re, shlex, subprocess, sys, tempfile, shutil, os
from pathlib import Path

page = Path(sys.argv[1])
binary = os.path.abspath(sys.argv[2] if len(sys.argv) > 2 else "target/release/takeoff")
only = {int(a) for a in sys.argv[3:]}
root = Path.cwd()
lines = page.read_text().split("\n")
out, i = [], 0
# As tests/guide.rs runs them: in one scratch folder per page, with
# `fixtures/` linked into it, in order.
scratch = tempfile.mkdtemp()
os.symlink(root / "fixtures", Path(scratch) / "fixtures")
while i < len(lines):
    out.append(lines[i])
    if lines[i].strip() != "```console":
        i += 1
        continue
    i += 1
    while i < len(lines) and lines[i].strip() != "```":
        if not lines[i].startswith("$ takeoff"):
            out.append(lines[i]); i += 1; continue
        cmd_line = i + 1
        out.append(lines[i])
        args = shlex.split(lines[i][2:])[1:]
        i += 1
        old = []
        while i < len(lines) and not lines[i].startswith("$ ") and lines[i].strip() != "```":
            old.append(lines[i]); i += 1
        if only and cmd_line not in only:
            out.extend(old); continue
        p = subprocess.run([binary] + args, capture_output=True, text=True, cwd=scratch)
        new = p.stdout.rstrip("\n").split("\n") if p.stdout else []
        sm = difflib.SequenceMatcher(a=old, b=new, autojunk=False)
        merged = []
        for op, a0, a1, b0, b1 in sm.get_opcodes():
            seg = old[a0:a1]
            if op == "equal":
                merged += seg
            elif "..." in seg:
                merged += ["..."]
            elif op in ("replace", "insert"):
                merged += new[b0:b1]
        out.extend(merged)
    continue
page.write_text("\n".join(out))
shutil.rmtree(scratch)
