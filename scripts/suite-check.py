#!/usr/bin/env python3
"""Which of a crate-only mutation run's survivors the binary's end-to-end
tests catch (docs/testing.md, issue 19).

cargo-mutants runs a crate's own tests (`-- --tests`); the workspace's
end-to-end tests (tests/*.rs of the `takeoff` binary) take minutes a mutant
and do not fit a whole sample. This plants each survivor of a run again,
one at a time, in a git worktree of the commit the run used, and runs the
end-to-end test targets chosen for its part of the crate (TARGETS below),
in the release profile the README's test command uses. A mutant is caught
when any of them fails.

Usage:
  scripts/suite-check.py RUN_DIR COMMIT [WORKTREE]
  scripts/suite-check.py mutants.out/fresh-fit-22of30 5cea779

RUN_DIR is a cargo-mutants output directory (its mutants.out/missed.txt
and diff/); survivors listed in RUN_DIR/equivalent.txt, one name a line,
are skipped. Writes one line a mutant to RUN_DIR/suite-check.txt:
CAUGHT or MISSED, the seconds it took, the name, the targets run and the
first failing tests. Serial; about 1.5-3 minutes a mutant on 2 cores
(one rebuild of takeoff-fit and the binary, then the targets). Not in CI.
"""
import os
import re
import subprocess
import sys
import time

# The end-to-end targets that exercise each part of takeoff-fit.
TARGETS = [
    ("/discover/", ["discovery", "discovery_fixtures"]),
    ("/diagnose/", ["hidden", "realistic", "reliability"]),
    ("stats.rs", ["hidden", "realistic", "reliability"]),
    ("experimental.rs", ["squad", "report", "cli"]),
    ("ga.rs", ["nested", "minima", "identifiability"]),
    ("lm.rs", ["nested", "minima", "identifiability"]),
    ("profile.rs", ["identifiability", "cli", "report"]),
    ("", ["golden", "report", "cli", "readers", "curves"]),
]


def targets_for(path):
    return next(t for key, t in TARGETS if key in path)


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    run, commit = sys.argv[1], sys.argv[2]
    work = sys.argv[3] if len(sys.argv) > 3 else "/tmp/takeoff-suite-check"
    repo = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    missed = os.path.join(run, "mutants.out", "missed.txt")
    diffs = os.path.join(run, "mutants.out", "diff")
    skip_file = os.path.join(run, "equivalent.txt")
    skip = set()
    if os.path.exists(skip_file):
        skip = {l.strip() for l in open(skip_file) if l.strip()}
    names = [l.strip() for l in open(missed) if l.strip() and l.strip() not in skip]
    if not os.path.isdir(work):
        subprocess.run(["git", "-C", repo, "worktree", "add", "-f", work, commit], check=True)
    out = open(os.path.join(run, "suite-check.txt"), "a")
    for name in names:
        m = re.match(r"(\S+?\.rs):(\d+):(\d+):", name)
        path, line, col = m.groups()
        diff = os.path.join(diffs, f"{path.replace('/', '__')}_line_{line}_col_{col}.diff")
        subprocess.run(["git", "-C", work, "checkout", "-q", "--", path], check=True)
        r = subprocess.run(
            ["patch", "-s", "--no-backup-if-mismatch", path],
            cwd=work, stdin=open(diff), capture_output=True, text=True,
        )
        if r.returncode:
            print("NOT PLANTED", name, r.stdout.strip(), file=out, flush=True)
            continue
        targets = targets_for(path)
        cmd = ["cargo", "test", "--release", "-q"] + [a for t in targets for a in ("--test", t)]
        t0 = time.time()
        r = subprocess.run(cmd, cwd=work, capture_output=True, text=True)
        failed = [l[5:].replace(" stdout ----", "") for l in r.stdout.splitlines() if l.startswith("---- ")]
        verdict = "CAUGHT" if r.returncode else "MISSED"
        if r.returncode and not failed and "error[" in r.stderr:
            verdict = "UNVIABLE"
        print(verdict, f"{time.time() - t0:.0f}s", name, "|", " ".join(targets), "|",
              "; ".join(failed[:4]), file=out, flush=True)
        subprocess.run(["git", "-C", work, "checkout", "-q", "--", path], check=True)


if __name__ == "__main__":
    main()
