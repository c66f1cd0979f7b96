#!/usr/bin/env python3
"""Runs `takeoff diagnose` on every real stance in ../shared/realdata/ and
prints one row per stance: what a new user would see.

The files there are not part of this repository (only the Fukuchi 2017 data
have an open licence; the others have none stated), so this is a check run
by hand, not a test. Each stance CSV gets a sidecar in a scratch folder with
the values a user would write: the measured mass and speed from the folder's
SOURCE.md (a drop jump: 0.5 m/s, the model needs some forward speed), a vertical touch-down velocity of -0.4 m/s, a leg length of
0.53 x body height and an angle of attack of 68 deg (typical literature
values, not measurements). Standard library only. From the repository root:

    python3 scripts/realdata-check.py [--realdata DIR] [--bin target/release/takeoff]
        [--model two-mass] [--limit N] [--out DIR] [-- extra takeoff arguments]

Writes each diagnosis's JSON into --out (default /tmp/realdata-check) and a
summary table (markdown) on stdout.
"""
import argparse
import json
import shutil
import subprocess
import sys
import time
from pathlib import Path

# folder -> (glob, mass kg, speed m/s, body height m); from each SOURCE.md.
SETS = {
    "dorn2012-JA1": [
        ("JA1Gait35_sprint9.5ms_stance*_plate*.csv", 75.9, 9.51, 1.80),
        ("JA1Gait21_jog3.5ms_stance*_plate*.csv", 75.9, 3.54, 1.80),
    ],
    "uwa-maxsprint-20PRE": [("maxSprint_6.6ms_stance*_plate*.csv", 69.3, 6.6, 1.865)],
    "fukuchi2017-treadmill": [
        ("stances/RBDS008_run3.5ms_rearfoot_stance00[1-5].csv", 69.0, 3.5, 1.80),
        ("stances/RBDS002_run4.5ms_forefoot_stance00[1-5].csv", 80.0, 4.5, 1.83),
    ],
    "hamner2013-s10": [
        ("s10_run5ms_stance0[1-3]_*.csv", 69.3, 5.0, 1.80),
        ("s10_run3ms_stance0[1-3]_*.csv", 69.3, 3.0, 1.80),
    ],
    "dropjump-geiger": [("dropjump_contact.csv", 60.0, 0.5, 1.70)],
}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--realdata", default="../shared/realdata")
    ap.add_argument("--bin", default="target/release/takeoff")
    ap.add_argument("--model", default="two-mass")
    ap.add_argument("--limit", type=int, default=0, help="stances per set (0: all)")
    ap.add_argument("--out", default="/tmp/realdata-check")
    ap.add_argument("extra", nargs="*")
    a = ap.parse_args()
    root, out = Path(a.realdata), Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    print(f"| stance | exit | s | RMSE N | floor N (source) | first candidate | significant | touch-down check | missing force | verdict |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for folder, sets in SETS.items():
        for pattern, mass, speed, height in sets:
            files = sorted((root / folder).glob(pattern))
            if a.limit:
                files = files[: a.limit]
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
                cmd = [a.bin, "diagnose", str(dst), "--model", a.model, "--bootstrap", "0", "--json"] + a.extra
                t0 = time.time()
                p = subprocess.run(cmd, capture_output=True, text=True)
                dt = time.time() - t0
                (out / (f.stem + ".diagnosis.json")).write_text(p.stdout)
                (out / (f.stem + ".stderr.txt")).write_text(p.stderr)
                row(f.name, p, dt)


def row(name, p, dt):
    if p.returncode not in (0, 3) or not p.stdout.strip():
        err = p.stderr.strip().splitlines()
        print(f"| {name} | {p.returncode} | {dt:.1f} | - | - | - | - | - | - | {err[0][:120] if err else ''} |")
        return
    try:
        d = json.loads(p.stdout)
    except json.JSONDecodeError:
        print(f"| {name} | {p.returncode} | {dt:.1f} | unreadable JSON | | | | | | |")
        return
    d = d.get("diagnosis", d)
    cands = d.get("candidates", [])
    first = cands[0]["effect"] if cands else "-"
    sig = ",".join(c["effect"] for c in cands if c.get("significant")) or "none"
    tc = d.get("touchdown_check")
    if isinstance(tc, dict):
        est = tc.get("estimated") or {}
        num = lambda v, fmt: "-" if v is None else format(v, fmt)
        check = (
            f"{num(est.get('angle_of_attack_deg'), '.1f')} deg, {num(est.get('vy_m_s'), '+.2f')} m/s"
            f"{'' if tc.get('consistent') else ' (inconsistent)'}"
        )
    else:
        check = "-"
    floor = d.get("noise_floor_N", float("nan"))
    mf = d.get("missing_force") or {}
    if mf.get("present"):
        dep = (mf.get("depends_on") or [{}])[0]
        pe = mf.get("proposed_effect") or {}
        after = pe.get("rmse_after_N")
        missing = (
            f"{dep.get('variable', '-')}, {mf.get('peak_N', 0):+.0f} N at {1e3 * mf.get('peak_time_s', 0):.0f} ms"
            f"{'' if after is None else f', proposed: {after:.1f} N'}{' (ambiguous)' if mf.get('ambiguous') else ''}"
        )
    else:
        missing = "none" if mf else "-"
    print(
        f"| {name} | {p.returncode} | {dt:.1f} | {d.get('rmse_N', float('nan')):.1f} | {floor:.1f} ({d.get('noise_source', '')}) "
        f"| {first} | {sig} | {check} | {missing} | {d.get('verdict', '')[:140]} |"
    )


if __name__ == "__main__":
    sys.exit(main())
