#!/usr/bin/env bash
# Runs every command of the takeoff binary on the shipped fixtures and keeps
# what each printed and wrote, so that two builds can be compared with
# `diff -r OUT_A OUT_B` (a restructuring should change nothing but the
# fields added on purpose).
#
#   scripts/capture-outputs.sh OUT [BINARY]
#
# BINARY defaults to target/release/takeoff. Runs from the repository root.
# The output folder's path is written as OUT in everything captured.
set -euo pipefail
out=${1:?usage: scripts/capture-outputs.sh OUT [BINARY]}
bin=$(realpath "${2:-target/release/takeoff}")
cd "$(dirname "$0")/.."
root=$(pwd)
mkdir -p "$out"
out=$(realpath "$out")
run() { # name, then the command's arguments
    local name=$1; shift
    (cd "$root" && "$bin" -q "$@" >"$out/$name.stdout" 2>"$out/$name.stderr"; echo $? >"$out/$name.rc") || true
}
run simulate-json simulate --model two-mass --set k=15000 --json
run simulate-text simulate --model spring-mass-lengthening
run simulate-csv simulate --model two-mass --out "$out/simulate.csv" --force
run sweep sweep --model spring-mass --alpha 55:75:5 --stiffness 10000:30000:5 --out "$out/sweep" --force --json --report "$out/sweep-report"
run fit-json fit fixtures/trials/demo.csv --model two-mass --json --out "$out/fit.json" --force --report "$out/fit-report"
run fit-text fit fixtures/trials/demo.csv --model spring-mass
run fit-real fit fixtures/real/fukuchi2017/RBDS008_rearfoot_stance001.csv --model spring-mass-lengthening --json
run diagnose diagnose fixtures/hidden/leg-damping.csv --model spring-mass --json --out "$out/diagnosis.json" --force --report "$out/diagnose-report"
run ladder ladder fixtures/hidden/paper-ladder.csv --json --out "$out/ladder.json" --force --report "$out/ladder-report"
run ladder-paper ladder fixtures/trials/demo.csv --paper --json
run batch batch fixtures/io/manifest.csv --model spring-mass --out "$out/batch" --force --jobs 1 --report "$out/batch-report"
run table1 table1 "$out/batch" --json
run report-fit report "$out/fit.json" --out "$out/report-fit" --force
run report-diagnosis report "$out/diagnosis.json" --out "$out/report-diagnosis" --force
run report-ladder report "$out/ladder.json" --out "$out/report-ladder" --force
run report-batch report "$out/batch" --out "$out/report-batch" --force
run demo demo --out "$out/demo" --force
# The output folder's own path appears in messages and reports; name it OUT
# so that captures into two folders compare equal.
grep -rlF "$out" "$out" | while read -r f; do sed -i "s#$out#OUT#g" "$f"; done
echo "captured into $out"
