#!/usr/bin/env bash
# tools/compare_runs tells runs that agree from runs that do not: case 3.1 (coarse, to 20 us)
# on 1 and 2 threads agrees bit for bit (the state does not depend on the thread count), as
# does a run with --low-memory (the neighbour pairs evaluated in each pass, not stored); at a
# spacing 5e-12 smaller (the same particles, moved by round-off, so every value and frame
# time differs in its last digits) it differs bit for bit (exit 1) and agrees within 1e-6;
# with a frame missing, or a folder that is no run, it says so.
# Usage: compare_runs.sh ANVIL SOURCE_DIR WORK_DIR PYTHON
set -euo pipefail
anvil=$1 src=$2 work=$3 python=$4
rm -rf "$work"
mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }
compare() { "$python" "$src/tools/compare_runs" "$@"; }
run() {  # run NAME SPACING_FACTOR THREADS [OPTION...]
  "$anvil" run "$src/cases/plate_wave.yaml" --end-time 20e-6 --spacing-factor "$2" --threads "$3" --out "$work/$1" "${@:4}" \
    >"$work/$1.log" 2>&1 || { cat "$work/$1.log"; fail "the run $1 failed"; }
}
run one 2 1
run two 2 2
run nudged 1.99999999999 1
run low 2 2 --low-memory
compare "$work/one" "$work/two" || fail "1 and 2 threads do not agree bit for bit"
compare "$work/one" "$work/low" || fail "--low-memory does not agree bit for bit"
set +e
compare "$work/one" "$work/nudged" >"$work/nudged.txt"
code=$?
set -e
[ "$code" -eq 1 ] || { cat "$work/nudged.txt"; fail "a nudged spacing passes for the same bits (exit $code)"; }
grep -q "not the same bits" "$work/nudged.txt" || { cat "$work/nudged.txt"; fail "the difference is not told"; }
compare "$work/one" "$work/nudged" --tolerance 1e-6 || fail "a nudged spacing is not within 1e-6"
cp -r "$work/two" "$work/short"
sed -i '/_000002\./d' "$work/short/series.pvd"
set +e
compare "$work/one" "$work/short" >/dev/null; c1=$?
compare "$work/one" "$work/no_such_run" 2>/dev/null; c2=$?
set -e
[ "$c1" -eq 1 ] || fail "a run with a frame fewer passes (exit $c1)"
[ "$c2" -eq 2 ] || fail "a folder that is no run gives exit $c2, not 2"
echo "compare_runs: same bits (threads, --low-memory), round-off and a missing frame told apart"
