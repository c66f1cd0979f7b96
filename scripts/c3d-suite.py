#!/usr/bin/env python3
"""Runs `takeoff convert` over every file of the c3d.org test suite and prints a table.

The suite is not the project's (see /work/shared/c3d-samples/SOURCE.md): it is read where it
lies and never copied into the repository. For each file: `takeoff convert FILE --list --json`
(layout and plates), then `takeoff convert FILE --out TMP.csv --json` (the plate takeoff
chooses, read as a trial), and the outcome beside the one expected from the sample's readme
(EXPECTED below). Sample_10's TYPE-2 and TYPE-4 files, made from one source, are compared
sample by sample.

Usage: scripts/c3d-suite.py [--suite DIR] [--bin target/release/takeoff] [--markdown]
Exit 1 if any file's outcome differs from the expected one.
"""

import argparse
import csv
import json
import os
import subprocess
import sys
import tempfile

# Expected outcome per file, from each sample's readme:
#   read      forces read and a single contact found
#   read*     forces read; no single contact (walking over several plates, standing,
#             several steps: the readme's trial is not one take-off)
#   no-plate  refused: the file describes no force plate (the readme says so, or the file
#             holds markers or EMG only)
#   no-load   refused: the plates carry no load (the readme says the analog data are empty)
EXPECTED = {
    # sample_00: vendors' own files (2019).
    "sample_00/Advanced Realtime Tracking GmbH/arthuman-sample.c3d": "no-plate",
    "sample_00/Codamotion/codamotion_gaitwands_19970212.c3d": "read",
    "sample_00/Codamotion/codamotion_gaitwands_20150204.c3d": "read",
    "sample_00/Cometa Systems/EMG Data Cometa.c3d": "no-plate",
    "sample_00/Innovative Sports Training/Gait with EMG.c3d": "read*",
    "sample_00/Innovative Sports Training/Static Pose.c3d": "read*",
    "sample_00/Motion Analysis Corporation/Sample_Jump2.c3d": "read*",
    "sample_00/Motion Analysis Corporation/Walk1.c3d": "read",
    "sample_00/NexGen Ergonomics/test1.c3d": "no-plate",
    # sample_01, sample_02: one trial in the six processor/storage variants.
    **{f"sample_01/Eb015{v}.c3d": "read" for v in ["pi", "pr", "si", "sr", "vi", "vr"]},
    **{f"sample_02/{v}.c3d": "read" for v in
       ["dec_int", "dec_real", "pc_int", "pc_real", "sgi_int", "sgi_real"]},
    "sample_03/gait-pig-nz.c3d": "read",
    "sample_03/gait-pig.c3d": "read",
    "sample_03/gait-raw.c3d": "read",
    "sample_04/sub_labels.c3d": "read",
    # MACsample: "does not have FORCE_PLATFORM parameters".
    "sample_06/MACsample.c3d": "no-plate",
    "sample_06/newwalk.c3d": "read",
    # "does not contain any valid 3D data points or significant analog data values".
    "sample_07/16bitanalog.c3d": "no-load",
    # sample_08: parameters in blocks 2, 2, 11, 2 and 7: identical data.
    **{f"sample_08/{v}.c3d": "read" for v in ["EB015PI", "TESTAPI", "TESTBPI", "TESTCPI", "TESTDPI"]},
    **{f"sample_09/{v}.c3d": "read" for v in ["PlugInC3D", "PolygonC3D", "VER4C3D"]},
    "sample_10/TYPE-2.C3D": "read",
    "sample_10/TYPE-2a.c3d": "read",
    "sample_10/TYPE-3.c3d": "read",
    "sample_10/TYPE-4.C3D": "read",
    "sample_10/TYPE-4a.c3d": "read",
    # "very poor quality analog data due to local lab artifacts". evart.c3d: its channels move
    # by hundreds of counts, but by its own scales (ANALOG:SCALE 1 V for all, 24 values for 28
    # channels, GEN_SCALE 0.000488) its plates stay below 40 N; CHANNEL has 6 rows for
    # 8-channel plates (read in order, with a warning). Not confirmed by the readme.
    "sample_11/2198928.c3d": "read",
    "sample_11/evart.c3d": "no-load",
    # Phoenix: no FORCE_PLATFORM:USED; the last block is cut short (warning).
    **{f"sample_13/{v}.c3d": "no-plate" for v in ["Dance", "Dance1", "golfswing", "golfswing1"]},
    # Analog blocks written out of order: several "contacts" in the Fz channels.
    "sample_14/sample14.c3d": "read*",
    # Peak: a force-plate vector test, several loadings.
    "sample_15/FP1.C3D": "read*",
    "sample_15/FP2.C3D": "read*",
    # SIMI: "only contain point data without any associated analog data".
    **{f"sample_16/{v}.c3d": "no-plate" for v in ["basketball", "giant", "golf"]},
    # 14 plates, "applying a force to each plate".
    "sample_17/128analogchannels.c3d": "read",
    "sample_18/bad_parameter_section.c3d": "read",
    "sample_20/phasespace_sample.c3d": "no-plate",
    # "data that does not match the parameters ... will be read incorrectly".
    "sample_21/sample21.c3d": "read*",
    "sample_22/BKINtechnologies.c3d": "no-plate",
    "sample_23/Vicon_analysis.c3d": "read",
    # "the parameters define a force plate but there is not analog data associated with it".
    "sample_24/MotionMonitorC3D.c3d": "no-load",
    **{f"sample_25/{v}.c3d": "read" for v in ["analogfpscale03", "analogfpscale04", "analogfpscale04i"]},
    **{f"sample_26/{v}.c3d": "read" for v in
       ["Capture0002", "Capture0003", "Capture0004", "Walking_Hybrid_1_1", "Walking_Hybrid_1_2",
        "Walking_Hybrid_1_3", "Walking_Hybrid_1_4", "Walking_Hybrid_1_5", "Walking_Hybrid_2"]},
    "sample_26/Capture0008_Standing.c3d": "read*",
    "sample_26/Standing_Hybrid_1.c3d": "no-plate",
    # Not in the readme (a Qualisys collection): the raw channels of both plates stay within
    # 0.06 V (below 30 N) throughout: nobody stood on them.
    "sample_26/Standing_Hybrid_2.c3d": "no-load",
    "sample_27/kyowadengyo.c3d": "read",
    "sample_28/dynamic.C3D": "read",
    "sample_28/standing.C3D": "read*",
    "sample_28/type1.C3D": "read",
    "sample_29/Facial-Sing.c3d": "no-plate",
    "sample_30/admarche2.c3d": "read",
    "sample_30/emgwl.c3d": "no-plate",
    "sample_30/marche281.c3d": "no-plate",
    "sample_32/vicon_zerowire.c3d": "read",
    # Static trial.
    "sample_33/bigparlove.c3d": "read*",
    **{f"sample_34/{v}.c3d": "no-plate" for v in ["AlbertoINT", "AlbertoREAL", "Basketball"]},
    **{f"sample_37/ART-Human_{v}.c3d": "no-plate" for v in
       ["2persons_integer", "hands_real_no6dof", "real", "tools_integer_6dofLimbs"]},
}

# The numbers readmes give (markers, analog channels, frames, frame rate Hz, analog rate Hz),
# checked against `--list`.
DOCUMENTED = {
    **{f"sample_02/{v}.c3d": (36, 16, 89, 50.0, 200.0) for v in
       ["dec_int", "dec_real", "pc_int", "pc_real", "sgi_int", "sgi_real"]},
    "sample_07/16bitanalog.c3d": (27, 40, 237, 60.0, 600.0),
    **{f"sample_08/{v}.c3d": (26, 16, 450, 50.0, 200.0) for v in
       ["EB015PI", "TESTAPI", "TESTBPI", "TESTCPI", "TESTDPI"]},
    "sample_10/TYPE-2.C3D": (13, 6, 199, 60.0, 1200.0),
    "sample_10/TYPE-4.C3D": (13, 6, 199, 60.0, 1200.0),
    "sample_10/TYPE-2a.c3d": (25, 20, 360, 60.0, 960.0),
    "sample_10/TYPE-4a.c3d": (25, 20, 360, 60.0, 960.0),
}


def vendor(rel, listing):
    if listing and listing.get("manufacturer"):
        return listing["manufacturer"][:28]
    parts = rel.split("/")
    return parts[1][:28] if parts[0] == "sample_00" else ""


def run(args, cmd):
    p = subprocess.run([args.bin] + cmd, capture_output=True, text=True)
    return p.returncode, p.stdout, p.stderr


def classify(code, out, err, listing):
    if code == 0:
        done = json.loads(out)
        return ("read" if done["contact_s"] else "read*"), done
    text = err.strip().splitlines()[0] if err.strip() else f"exit {code}"
    if "describes no force plate" in text:
        return "no-plate", text
    if "carries no load" in text:
        return "no-load", text
    return "error", text


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--suite", default="/work/shared/c3d-samples")
    ap.add_argument("--bin", default=os.path.join(os.path.dirname(__file__), "..", "target", "release", "takeoff"))
    ap.add_argument("--markdown", action="store_true")
    args = ap.parse_args()
    files = []
    for root, _, names in os.walk(args.suite):
        for n in names:
            if n.lower().endswith(".c3d"):
                files.append(os.path.relpath(os.path.join(root, n), args.suite))
    files.sort()
    rows, counts, mismatches, documented = [], {}, [], []
    tmp = tempfile.mkdtemp()
    for rel in files:
        path = os.path.join(args.suite, rel)
        code, out, err = run(args, ["convert", path, "--list", "--json"])
        listing = json.loads(out) if code == 0 else None
        plates = ""
        if listing:
            plates = " ".join(
                f"{p['number']}:T{p['plate_type']}" + {"carries": "", "no_load": "(0)", "unreadable": "(x)"}[p["load"]]
                for p in listing["plates"]) or "none"
        if rel in DOCUMENTED:
            got = (listing["markers"], listing["analog_channels"],
                   listing["frames"] + listing["frames_missing"],
                   round(listing["frame_rate_hz"], 2), round(listing["analog_rate_hz"], 2)) if listing else None
            documented.append((rel, DOCUMENTED[rel], got))
        code, out, err = run(args, ["convert", path, "--out", os.path.join(tmp, "p.csv"), "--force", "--json", "-q"])
        outcome, detail = classify(code, out, err, listing)
        peak = contact = ""
        if isinstance(detail, dict):
            peak = f"{detail['peak_vertical_n']:.1f}"
            contact = (f"{detail['contact_s'][0]:.3f}–{detail['contact_s'][1]:.3f} s"
                       if detail["contact_s"] else "no single contact")
        else:
            # The message without "error: " and the file's path, which the table names.
            contact = detail.removeprefix("error: ").removeprefix(path + ": ")[:110]
        expected = EXPECTED.get(rel, "?")
        ok = expected == outcome
        if not ok:
            mismatches.append((rel, expected, outcome, contact))
        counts[outcome] = counts.get(outcome, 0) + 1
        warn = " (cut short)" if listing and listing["frames_missing"] else ""
        rows.append((rel, vendor(rel, listing), plates, outcome + warn, expected, peak, contact))

    if args.markdown:
        print("| file | vendor | plates (type; (0) no load, (x) not read) | outcome | expected | peak fy N | contact |")
        print("|---|---|---|---|---|---|---|")
        for r in rows:
            print("| " + " | ".join(x.replace("|", "/") for x in r) + " |")
    else:
        for r in rows:
            print("\t".join(r))
    print()
    print("files:", len(files), "; outcomes:", ", ".join(f"{k} {v}" for k, v in sorted(counts.items())))

    # Sample_10: the TYPE-2 and TYPE-4 files come from one source.
    for a, b in [("TYPE-2.C3D", "TYPE-4.C3D"), ("TYPE-2a.c3d", "TYPE-4a.c3d")]:
        cols = []
        for n in (a, b):
            out = os.path.join(tmp, n + ".csv")
            run(args, ["convert", os.path.join(args.suite, "sample_10", n), "--plate", "1", "--out", out, "--force", "-q"])
            with open(out) as f:
                cols.append(list(csv.DictReader(f)))
        worst = {k: max(abs(float(x[k]) - float(y[k])) for x, y in zip(*cols)) for k in ("fx_N", "fy_N", "fz_N")}
        peak = max(abs(float(x["fy_N"])) for x in cols[0])
        print(f"sample_10 {a} vs {b}, plate 1: largest difference fx {worst['fx_N']:.2f} N, "
              f"fy {worst['fy_N']:.2f} N, fz {worst['fz_N']:.2f} N (peak fy {peak:.1f} N)")
    # Files the readmes say hold identical data in other layouts: the same forces.
    groups = {
        "sample_01 (6 processor/storage variants)": [f"sample_01/Eb015{v}.c3d" for v in ["pi", "pr", "si", "sr", "vi", "vr"]],
        "sample_02 (6 processor/storage variants)": [f"sample_02/{v}.c3d" for v in
                                                     ["pc_int", "pc_real", "dec_int", "dec_real", "sgi_int", "sgi_real"]],
        "sample_08 (parameters in blocks 2, 2, 11, 2, 7)": [f"sample_08/{v}.c3d" for v in
                                                           ["EB015PI", "TESTAPI", "TESTBPI", "TESTCPI", "TESTDPI"]],
    }
    for name, members in groups.items():
        tables = []
        for rel in members:
            out = os.path.join(tmp, "g.csv")
            run(args, ["convert", os.path.join(args.suite, rel), "--out", out, "--force", "-q"])
            with open(out) as f:
                tables.append([(float(r["fx_N"]), float(r["fy_N"]), float(r["fz_N"])) for r in csv.DictReader(f)])
        worst = max(abs(a - b) for t in tables[1:] for ra, rb in zip(tables[0], t) for a, b in zip(ra, rb))
        same_len = all(len(t) == len(tables[0]) for t in tables)
        print(f"{name}: largest force difference from {members[0].split('/')[1]} {worst:.2e} N"
              f"{'' if same_len else ' (lengths differ)'}")
    agree = [d for d in documented if d[1] == d[2]]
    print(f"numbers the readmes give (markers, analog channels, frames, rates): "
          f"{len(agree)} of {len(documented)} files agree")
    for rel, want, got in documented:
        if want != got:
            mismatches.append((rel, "readme " + str(want), "read " + str(got), ""))
    for m in mismatches:
        print("MISMATCH", *m, sep="\t")
    return 1 if mismatches else 0


if __name__ == "__main__":
    sys.exit(main())
