#!/usr/bin/env bash
# A/B timing of the model benchmarks: the working tree against another
# commit, run alternately on one pinned core.
#
# The machine this project is developed on is a shared 2-vCPU VM whose speed
# drifts by up to 1.5x from one minute to the next (steal time), so a wall
# time means something only next to a reference measured in the same
# minutes. This builds the bench binary of REF (default: the last commit of
# the first session's model work, 27a6ace) in a worktree under
# target/bench-ab/, builds the working tree's, and runs SECTION of both
# alternately ROUNDS times, each pinned to CPU 0 with taskset.
#
# Usage:
#   scripts/bench-ab.sh [REF] [SECTION] [ROUNDS]
#   scripts/bench-ab.sh 27a6ace sim 6
#
# SECTION is one of the bench's sections (sim, summary, accuracy,
# grid-accuracy, sweep); only the two-mass line of `sim` is printed for
# `sim`, everything for the others.
set -euo pipefail
cd "$(dirname "$0")/.."

ref="${1:-27a6ace}"
section="${2:-sim}"
rounds="${3:-6}"

root="$PWD/target/bench-ab"
tree="$root/tree-$ref"
mkdir -p "$root"
if [[ ! -d "$tree" ]]; then
    git worktree add --detach "$tree" "$ref" >/dev/null
fi

bench_bin() {
    # Prints the path of the bench binary built in $1 with target dir $2.
    (cd "$1" && CARGO_TARGET_DIR="$2" cargo bench -p takeoff-model --no-run 2>&1) |
        sed -n 's/.*Executable benches\/model.rs (\(.*\))/\1/p' | tail -1
}

a=$(bench_bin "$tree" "$root/target-$ref")
b=$(bench_bin "$PWD" "$PWD/target")
if [[ -z "$a" || -z "$b" ]]; then
    echo "bench-ab: could not build the bench binaries" >&2
    exit 1
fi
[[ "$a" = /* ]] || a="$tree/$a"
[[ "$b" = /* ]] || b="$PWD/$b"

pin=()
if command -v taskset >/dev/null; then
    pin=(taskset -c 0)
fi

run() {
    if [[ "$section" == sim ]]; then
        "${pin[@]}" "$1" sim | grep '^| two-mass' | cut -d'|' -f3
    else
        "${pin[@]}" "$1" "$section"
    fi
}

echo "A = $ref, B = working tree; section $section, $rounds rounds, pinned: ${pin[*]:-no}"
for ((i = 1; i <= rounds; i++)); do
    echo "round $i  A: $(run "$a")"
    echo "round $i  B: $(run "$b")"
done
