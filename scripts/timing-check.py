#!/usr/bin/env python3
"""Times `fit`, `diagnose` and `ladder` on one core at the default settings on
every real stance in ../shared/realdata/ and every shipped fixture, against
issue 13's budget (fit <= 1 s, diagnosis <= 3 s, a ladder from spring-mass
<= 10 s), and prints a markdown table with the slowest cases.

The real recordings are not part of the repository (see
scripts/realdata-check.py for the sidecars a user would write), so this is a
check run by hand on an otherwise idle machine; its results go into
docs/performance.md. Standard library only. From the repository root:

    python3 scripts/timing-check.py [--bin target/release/takeoff] [--limit N]
        [--commands fit,diagnose,ladder] [--out DIR]
"""
import argparse
import importlib.util
import json
import os
import shutil
import subprocess
import time
from pathlib import Path

BUDGET = {"fit": 1.0, "diagnose": 3.0, "ladder": 10.0}


def realdata_sets():
    spec = importlib.util.spec_from_file_location(
        "realdata_check", Path(__file__).with_name("realdata-check.py")
    )
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod.SETS


def trials(root, out, limit):
    """(label, csv path) of every real stance (with a user's sidecar) and fixture."""
    for folder, sets in realdata_sets().items():
        for pattern, mass, speed, height in sets:
            files = sorted((root / folder).glob(pattern))
            if limit:
                files = files[:limit]
            for f in files:
                dst = out / f.name
                shutil.copyfile(f, dst)
                side = {
                    "mass_kg": mass,
                    "touchdown_velocity_m_s": [speed, -0.4],
                    "leg_length_m": round(0.53 * height, 3),
                    "angle_of_attack_deg": 68.0 if speed > 1.0 else 85.0,
                }
                dst.with_suffix(".json").write_text(json.dumps(side))
                yield f"realdata/{folder}/{f.name}", dst
    for sub in ["trials", "hidden", "realistic", "real/fukuchi2017", "squad"]:
        files = sorted(Path("fixtures", sub).glob("*.csv"))
        files = [f for f in files if not f.name.endswith(".truth.csv")]
        if limit:
            files = files[:limit]
        for f in files:
            yield f"fixtures/{sub}/{f.name}", f


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--realdata", default="../shared/realdata")
    ap.add_argument("--bin", default="target/release/takeoff")
    ap.add_argument("--limit", type=int, default=0, help="files per set (0: all)")
    ap.add_argument("--commands", default="fit,diagnose,ladder")
    ap.add_argument("--out", default="/tmp/timing-check")
    a = ap.parse_args()
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    env = dict(os.environ, RAYON_NUM_THREADS="1")
    cmds = a.commands.split(",")
    rows = []
    print("| trial | " + " | ".join(f"{c} s (exit)" for c in cmds) + " |")
    print("|---|" + "---|" * len(cmds))
    for label, path in trials(Path(a.realdata), out, a.limit):
        cells = []
        for c in cmds:
            cmd = [a.bin, "-q", c, str(path), "--json"]
            t0 = time.time()
            p = subprocess.run(cmd, capture_output=True, text=True, env=env)
            dt = time.time() - t0
            rows.append((c, dt, label, p.returncode))
            flag = " **over**" if dt > BUDGET[c] else ""
            cells.append(f"{dt:.2f} ({p.returncode}){flag}")
        print(f"| {label} | " + " | ".join(cells) + " |", flush=True)
    print()
    for c in cmds:
        ts = sorted((r for r in rows if r[0] == c), key=lambda r: -r[1])
        over = sum(1 for r in ts if r[1] > BUDGET[c])
        if ts:
            print(
                f"* {c}: slowest {ts[0][1]:.2f} s ({ts[0][2]}), median "
                f"{ts[len(ts) // 2][1]:.2f} s, {over} of {len(ts)} over {BUDGET[c]:.0f} s"
            )


if __name__ == "__main__":
    main()
