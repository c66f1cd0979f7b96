#!/usr/bin/env bash
# Checks the C3D import of takeoff-io against hand-made stance CSVs of real recordings.
#
# The Dorn et al. (2012) C3D files in shared/realdata/dorn2012-JA1 have no licence, so they
# are never copied into the repository and no test reads them. This script reads them where
# they are, runs crates/takeoff-io/examples/check_c3d.rs on every stance listed in each
# *_stances_summary.csv and fails if any force sample differs from the CSV by more than
# 1e-3 N. (The CSVs are rounded to 0.001 N, so about 5e-4 N is the best possible.)
#
# Usage: scripts/check-realdata-c3d.sh [REALDATA_DIR]   (default: ../shared/realdata or
#        /work/shared/realdata)
set -euo pipefail

here="$(cd "$(dirname "$0")/.." && pwd)"
realdata="${1:-}"
if [[ -z "$realdata" ]]; then
    for candidate in "$here/../shared/realdata" /work/shared/realdata; do
        if [[ -d "$candidate" ]]; then realdata="$candidate"; break; fi
    done
fi
dorn="$realdata/dorn2012-JA1"
if [[ ! -d "$dorn" ]]; then
    echo "check-realdata-c3d: $dorn not found; nothing checked (pass the realdata folder as argument)"
    exit 0
fi

cd "$here"
cargo build --release -q -p takeoff-io --example check_c3d
bin="$here/target/release/examples/check_c3d"

status=0
for summary in "$dorn"/*_stances_summary.csv; do
    stem="$(basename "$summary" | cut -d_ -f1)"       # JA1Gait35
    c3d="$dorn/$stem.c3d"
    # Columns differ between summaries: find "file" and "t_start_s" by name.
    args=()
    while IFS= read -r line; do args+=($line); done < <(
        awk -F, -v dir="$dorn" 'NR == 1 { for (i = 1; i <= NF; i++) col[$i] = i; next }
            { f = $col["file"]; p = f; sub(/.*plate/, "", p); sub(/\.csv$/, "", p);
              print dir "/" f, $col["t_start_s"], p }' "$summary")
    echo "== $c3d"
    "$bin" "$c3d" "${args[@]}" || status=1
done
exit $status
