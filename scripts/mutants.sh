#!/usr/bin/env bash
# Mutation testing of takeoff's rules (issue 19): cargo-mutants plants small
# bugs (an operator flipped, a constant changed, a function body replaced)
# one at a time and runs the crate's tests against each; a mutant that no
# test fails is a rule the suite does not hold.
#
#   scripts/mutants.sh PACKAGE FILE [MINUTES] [TESTS]
#   scripts/mutants.sh takeoff-fit identifiability.rs 45
#   scripts/mutants.sh takeoff-model outcome.rs 30 all
#
# TESTS: `lib` (the default: the crate's unit tests only) or `all` (every
# test target of the crate: takeoff-model's strong tests are its
# integration tests, tests/*.rs). FILE may be a glob ('**/effects/*.rs');
# MUTANTS_RE, if set, keeps only the mutants whose name matches it.
#
# Not in CI: a file of 100 mutants takes about 40 minutes on 2 cores (each
# mutant rebuilds the crate's unit tests in the release profile). The run
# works on a copy of the tree (never in place) and writes its report to
# mutants.out/PACKAGE-FILE/ (caught.txt, missed.txt, timeout.txt, unviable.txt).
# Results and the reasons survivors are harmless: docs/testing.md.
set -euo pipefail
cd "$(dirname "$0")/.."
package="${1:?package, e.g. takeoff-fit}"
file="${2:?file, e.g. identifiability.rs}"
minutes="${3:-45}"
tests="${4:-lib}"
command -v cargo-mutants >/dev/null || cargo install cargo-mutants --locked
out="mutants.out/${package}-${file//[\/*]/_}"
mkdir -p "$out"
extra=()
[ "$tests" = lib ] && extra=(-- --lib)
re=()
[ -n "${MUTANTS_RE:-}" ] && re=(--re "$MUTANTS_RE")
timeout "$((minutes * 60))" cargo mutants -p "$package" -f "$file" "${re[@]}" \
    --profile release -j 2 --timeout 180 -o "$out" "${extra[@]}" || true
for k in caught missed timeout unviable; do
    f="$out/mutants.out/$k.txt"
    printf '%-9s %s\n' "$k" "$( [ -f "$f" ] && wc -l < "$f" || echo 0)"
done
