#!/usr/bin/env bash
# Fuzzes the takeoff-io readers for a fixed short time.
#
# Needs a nightly Rust toolchain and cargo-fuzz (`cargo install cargo-fuzz`), because
# libFuzzer's instrumentation needs nightly-only compiler flags. If either is missing, this
# script says so and exits 0: fuzzing is an extra, not a gate.
#
# Usage: scripts/fuzz.sh [SECONDS_PER_TARGET]   (default 60; targets: trial_csv, trial_c3d)
set -euo pipefail

seconds="${1:-60}"
here="$(cd "$(dirname "$0")/.." && pwd)"

if ! cargo +nightly --version >/dev/null 2>&1; then
    echo "fuzz.sh: no nightly toolchain (rustup toolchain install nightly); fuzzing skipped"
    exit 0
fi
if ! cargo +nightly fuzz --version >/dev/null 2>&1; then
    echo "fuzz.sh: cargo-fuzz is not installed (cargo install cargo-fuzz); fuzzing skipped"
    exit 0
fi

cd "$here/fuzz"
# Seed corpora from the repository's own fixtures.
mkdir -p corpus/trial_csv corpus/trial_c3d
cp "$here"/fixtures/real/fukuchi2017/*.csv corpus/trial_csv/ 2>/dev/null || true
cp "$here"/fixtures/io/*.csv corpus/trial_csv/ 2>/dev/null || true
cp "$here"/fixtures/io/*.c3d corpus/trial_c3d/ 2>/dev/null || true
# The real C3D files have no licence: they are read in place as extra, read-only seed
# folders and never copied here. (New inputs libFuzzer derives from them land in the
# git-ignored corpus/ folder; do not commit it.)
c3d_seeds=()
for realdata in "$here/../shared/realdata" /work/shared/realdata; do
    if [[ -d "$realdata" ]]; then
        for d in "$realdata"/*/; do
            if compgen -G "$d*.c3d" >/dev/null; then c3d_seeds+=("$d"); fi
        done
        break
    fi
done

status=0
echo "== fuzzing trial_csv for $seconds s"
cargo +nightly fuzz run trial_csv corpus/trial_csv -- -max_total_time="$seconds" -max_len=65536 || status=1
echo "== fuzzing trial_c3d for $seconds s"
cargo +nightly fuzz run trial_c3d corpus/trial_c3d "${c3d_seeds[@]}" -- \
    -max_total_time="$seconds" -max_len=1048576 -rss_limit_mb=4096 || status=1
exit $status
