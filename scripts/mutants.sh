#!/usr/bin/env bash
# Mutation testing of takeoff's rules (issue 19): cargo-mutants plants small
# bugs (an operator flipped, a constant changed, a function body replaced)
# one at a time and runs the crate's tests against each; a mutant that no
# test fails is a rule the suite does not hold.
#
#   scripts/mutants.sh PACKAGE FILE [MINUTES] [TESTS]
#   scripts/mutants.sh takeoff-fit identifiability.rs 45
#   scripts/mutants.sh takeoff-model outcome.rs 30 all
#   MUTANTS_SAMPLE=12 scripts/mutants.sh takeoff-io '*' 60 all
#
# TESTS: `all` (the default: every test target of the crate, lib and
# tests/*.rs, not the doc tests: takeoff-model's strong tests are its
# integration tests) or `lib` (the crate's unit tests only). FILE may be a
# glob ('**/effects/*.rs', or '*' for the whole crate); MUTANTS_RE, if set,
# keeps only the mutants whose name matches it; MUTANTS_SAMPLE=N tests every
# N-th mutant of the crate's list (cargo-mutants' round-robin shard 0 of N:
# a systematic sample spread over every file, the same on every run).
#
# Not in CI. Builds use the `mutants` profile of Cargo.toml (incremental, no
# debug info, takeoff's crates at opt-level 1): a mutant of takeoff-model
# rebuilds in about 5 s and its tests take under a second, so a run goes at
# about 10 mutants a minute on 2 cores (takeoff-fit, whose tests fit, about
# half that). The run works on a copy of the tree with its target directory
# (never in place) and writes its report to mutants.out/PACKAGE-FILE/
# (caught.txt, missed.txt, timeout.txt, unviable.txt).
# Results and the reasons survivors are harmless: docs/testing.md.
set -euo pipefail
cd "$(dirname "$0")/.."
package="${1:?package, e.g. takeoff-fit}"
file="${2:?file, e.g. identifiability.rs}"
minutes="${3:-45}"
tests="${4:-all}"
command -v cargo-mutants >/dev/null || cargo install cargo-mutants --locked
out="mutants.out/${package}-${file//[\/*]/_}${MUTANTS_SAMPLE:+-every${MUTANTS_SAMPLE}}"
mkdir -p "$out"
extra=(-- --tests)
[ "$tests" = lib ] && extra=(-- --lib)
sample=()
[ -n "${MUTANTS_SAMPLE:-}" ] && sample=(--shard "0/$MUTANTS_SAMPLE" --sharding round-robin)
re=()
[ -n "${MUTANTS_RE:-}" ] && re=(--re "$MUTANTS_RE")
# Build the profile once here, so the copies start warm.
cargo test --profile mutants -p "$package" --no-run -q
timeout "$((minutes * 60))" cargo mutants -p "$package" -f "$file" "${re[@]}" "${sample[@]}" \
    --profile mutants --copy-target true -j 2 --timeout 120 -o "$out" "${extra[@]}" || true
for k in caught missed timeout unviable; do
    f="$out/mutants.out/$k.txt"
    printf '%-9s %s\n' "$k" "$( [ -f "$f" ] && wc -l < "$f" || echo 0)"
done
