#!/usr/bin/env bash
# A scene over 2 and 3 MPI ranks gives the one-process run's results bit for bit: every
# particle frame (a .pvtu of one piece per rank against the one-process .vtu: every array of
# every particle, matched by id, with the same bits: tools/compare_runs), the targets' frames
# and history.csv byte for byte (its sums over the particles, energies and reactions, are
# exact, exact_sum.hpp), series.pvd but for the particle files' names, and summary.json but
# for the wall clock and the distribution. The paper's three cases, the moving-punch forming
# case, the start of the closed-die forging (contact spread over the kernel) and a coarse 3-D
# Taylor bar (which re-partitions its particles on the way); one run with two threads per
# rank; the Taylor bar and the closed die with --low-memory (the pairs, ghosts among them,
# evaluated in each pass). Then the failures: a numerical failure ends every rank with exit code 3 and one
# message, a missing scene exits 2 with one message; and resumes on other numbers of ranks.
# Usage: distributed_runs.sh MPIRUN ANVIL SOURCE_DIR WORK_DIR PYTHON
set -euo pipefail
mpirun=$1 anvil=$2 src=$3 work=$4 python=$5
rm -rf "$work"
mkdir -p "$work"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
fail() { echo "FAIL: $*"; exit 1; }
ranks() { local n=$1; shift; "$mpirun" --oversubscribe -np "$n" "$@"; }

compare() {  # compare NAME REFERENCE_DIR DISTRIBUTED_DIR RANKS [resumed]
  local name=$1 ref=$2 run=$3 n=$4 resumed=${5:-}
  local targets frames piece
  frames=$(cd "$ref" && find frames -name 'particles_*.vtu' | sort)
  [ -n "$frames" ] || fail "$name: the reference wrote no frames"
  # Each frame a .pvtu and one piece per rank (a resumed run's earlier frames are as the run
  # before the checkpoint wrote them).
  if [ -z "$resumed" ]; then
    [ "$(echo "$frames" | sed 's/\.vtu$/.pvtu/')" = "$(cd "$run" && find frames -name 'particles_*.pvtu' | sort)" ] \
      || fail "$name on $n ranks: other particle frames than the one-process run's"
    for f in $frames; do
      for ((r = 0; r < n; ++r)); do
        [ -f "$run/${f%.vtu}_r$r.vtu" ] || fail "$name on $n ranks: no piece $r of $f"
      done
    done
  fi
  # No piece that its frame does not list (a resumed run removes the pieces of the frames it
  # writes again).
  for piece in $(cd "$run" && find frames -name 'particles_*_r*.vtu'); do
    grep -q "Source=\"$(basename "$piece")\"" "$run/${piece%_r*}.pvtu" 2>/dev/null \
      || fail "$name on $n ranks: $piece is not in its frame's .pvtu"
  done
  "$python" "$src/tools/compare_runs" "$ref" "$run" >"$run.compare" || { cat "$run.compare"; fail "$name on $n ranks: the frames differ"; }
  targets=$(cd "$ref" && find frames -name 'target_*' | sort)
  [ "$targets" = "$(cd "$run" && find frames -name 'target_*' | sort)" ] || fail "$name on $n ranks: other target frames"
  for f in $targets history.csv scene.resolved.yaml; do
    cmp -s "$ref/$f" "$run/$f" || fail "$name on $n ranks: $f differs from the one-process run's"
  done
  cmp -s "$ref/series.pvd" <(sed 's/\.pvtu"/.vtu"/' "$run/series.pvd") \
    || fail "$name on $n ranks: series.pvd differs from the one-process run's but for the .pvtu"
  python3 - "$ref" "$run" "$n" "$name" <<'PY'
import json, sys
ref, run, n, name = sys.argv[1], sys.argv[2], int(sys.argv[3]), sys.argv[4]
sa, sb = json.load(open(f"{ref}/summary.json")), json.load(open(f"{run}/summary.json"))
# Everything but the wall clock and the distribution itself, to the last bit.
skip = {"wall_seconds", "stepping_wall_seconds", "particle_steps_per_second", "distributed"}
for key in sa:
    if key not in skip:
        assert sa[key] == sb.get(key), f"{name} on {n} ranks: summary '{key}' {sa[key]} vs {sb.get(key)}"
d = sb["distributed"]
assert d["ranks"] == n and d["particles_per_rank_min"] > 0, d
assert d["particles_per_rank_max"] * n >= sa["particles"], d
PY
}

run_case() {  # run_case NAME SCENE ARGS...
  local name=$1 scene=$2
  shift 2
  "$anvil" run "$scene" --threads 1 --out "$work/$name-1" "$@" >"$work/$name-1.log" 2>&1 \
    || { cat "$work/$name-1.log"; fail "$name: the one-process run failed"; }
  for n in 2 3; do
    ranks "$n" "$anvil" run "$scene" --threads 1 --out "$work/$name-$n" "$@" >"$work/$name-$n.log" 2>&1 \
      || { cat "$work/$name-$n.log"; fail "$name on $n ranks failed"; }
    compare "$name" "$work/$name-1" "$work/$name-$n" "$n"
  done
  echo "$name: identical on 1, 2 and 3 ranks"
}

run_case plate_wave "$src/cases/plate_wave.yaml"
run_case rod_wedge "$src/cases/rod_wedge.yaml"
run_case bar_halfcircle "$src/cases/bar_halfcircle.yaml"
run_case forming "$src/cases/hard/forming.yaml"
# A die stroke with mass scaling and the contact force spread over the kernel (three passes,
# the ghosts refreshed between them).
run_case closed_die "$src/cases/forming/closed_die.yaml" --spacing-factor 2 --end-time 2e-4
run_case taylor "$src/cases/validation/taylor_copper_190.yaml" --spacing-factor 2 --end-time 60e-6
python3 -c "
import json, sys
d = json.load(open('$work/taylor-3/summary.json'))['distributed']
assert d['rebalances'] >= 1, f'the Taylor bar on 3 ranks was never re-partitioned: {d}'
print('taylor on 3 ranks: re-partitioned', d['rebalances'], 'times, same frames')"

# anvil estimate --ranks 3 against the 3-rank Taylor bar: the same particles per rank, and
# the halo share of its model (the bodies as a cube cut into cubes) within a factor 3 of the
# measured one (the bar is slender: its cuts are smaller than a cube's).
"$anvil" estimate "$src/cases/validation/taylor_copper_190.yaml" --spacing-factor 2 --ranks 3 --threads 1 --json \
  >"$work/estimate.json" || fail "anvil estimate --ranks 3 failed"
python3 - "$work/estimate.json" "$work/taylor-3/summary.json" <<'PY'
import json, sys
e, s = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
r, d = e["ranks"], s["distributed"]
assert r["ranks"] == 3 and abs(r["particles_per_rank"] * 3 - e["particles"]) < 1e-6 * e["particles"], r
assert abs(e["particles"] - s["particles"]) <= 0.02 * s["particles"], (e["particles"], s["particles"])
ratio = r["halo_share"] / d["halo_share"]
assert 1 / 3 <= ratio <= 3, f"estimated halo share {r['halo_share']:.3f}, measured {d['halo_share']:.3f}"
assert r["memory_bytes_per_rank"] < e["memory_bytes"] and r["seconds_per_step"] < e["seconds_per_step"], r
print(f"estimate --ranks 3: halo share {r['halo_share']:.3f} against {d['halo_share']:.3f} measured")
PY

# Two threads per rank.
ranks 2 "$anvil" run "$src/cases/plate_wave.yaml" --threads 2 --out "$work/threads" >"$work/threads.log" 2>&1 \
  || { cat "$work/threads.log"; fail "plate_wave on 2 ranks x 2 threads failed"; }
compare plate_wave_threads "$work/plate_wave-1" "$work/threads" 2

# --low-memory over ranks, against the one-process runs without it.
ranks 3 "$anvil" run "$src/cases/validation/taylor_copper_190.yaml" --spacing-factor 2 --end-time 60e-6 --threads 1 \
  --low-memory --out "$work/taylor-low" >"$work/taylor-low.log" 2>&1 \
  || { cat "$work/taylor-low.log"; fail "the Taylor bar on 3 ranks with --low-memory failed"; }
compare taylor_low_memory "$work/taylor-1" "$work/taylor-low" 3
ranks 2 "$anvil" run "$src/cases/forming/closed_die.yaml" --spacing-factor 2 --end-time 2e-4 --threads 1 \
  --low-memory --out "$work/closed_die-low" >"$work/closed_die-low.log" 2>&1 \
  || { cat "$work/closed_die-low.log"; fail "the closed die on 2 ranks with --low-memory failed"; }
compare closed_die_low_memory "$work/closed_die-1" "$work/closed_die-low" 2
echo "taylor, closed_die with --low-memory: identical to the one-process runs"

# A numerical failure (the guard, on whichever rank holds the particle): exit 3 on all, one message.
set +e
ranks 3 "$anvil" run "$src/tests/cases/unstable_fixed_step.yaml" --threads 1 --out "$work/unstable" >"$work/unstable.log" 2>&1
code=$?
set -e
[ "$code" -eq 3 ] || { cat "$work/unstable.log"; fail "a numerical failure on 3 ranks exited $code, not 3"; }
[ "$(grep -c 'numerical failure at' "$work/unstable.log")" -eq 1 ] || { cat "$work/unstable.log"; fail "the failure is not told once"; }
# Each rank checks its own particles; the one reported is the one a single process finds
# first (the same field, particle and step).
set +e
"$anvil" run "$src/tests/cases/unstable_fixed_step.yaml" --threads 1 --out "$work/unstable-1" >"$work/unstable-1.log" 2>&1
set -e
[ "$(grep 'numerical failure at' "$work/unstable.log")" = "$(grep 'numerical failure at' "$work/unstable-1.log")" ] \
  || { cat "$work/unstable.log" "$work/unstable-1.log"; fail "3 ranks tell another failure than one process"; }

# Bad input: exit 2, the message once.
set +e
ranks 3 "$anvil" run "$work/no_such_scene.yaml" --out "$work/missing" >"$work/missing.log" 2>&1
code=$?
set -e
[ "$code" -eq 2 ] || { cat "$work/missing.log"; fail "a missing scene on 3 ranks exited $code, not 2"; }
[ "$(grep -c 'no_such_scene.yaml' "$work/missing.log")" -eq 1 ] || { cat "$work/missing.log"; fail "the missing scene is not named once"; }

# The commands meant for one process (check, estimate, mesh, --version) say their piece once
# under mpirun: rank 0 alone does them.
"$anvil" check "$src/cases/plate_wave.yaml" >"$work/check-1.log" 2>&1 || fail "anvil check failed"
ranks 3 "$anvil" check "$src/cases/plate_wave.yaml" >"$work/check-3.log" 2>&1 || { cat "$work/check-3.log"; fail "anvil check on 3 ranks failed"; }
# (The memory line differs: the memory available changes from one moment to the next.)
cmp -s <(grep -v 'memory:' "$work/check-1.log") <(grep -v 'memory:' "$work/check-3.log") \
  || { cat "$work/check-3.log"; fail "anvil check on 3 ranks does not print as one process does"; }
[ "$(ranks 3 "$anvil" --version | grep -c '^anvil')" -eq 1 ] || fail "anvil --version on 3 ranks does not print once"

echo "failures: exit 3 and 2 on every rank, one message each"

# Checkpoints: a 2-rank run killed with -9 after its checkpoint at 25 us and resumed on 3
# ranks gives the one-process run's frames (the checkpoint holds every particle in the
# scene's order, so any number of ranks resumes it).
options=(--threads 1 --end-time 80e-6 --checkpoint-interval 25e-6)
"$anvil" run "$src/cases/plate_wave.yaml" --out "$work/resume-ref" "${options[@]}" >"$work/resume-ref.log" 2>&1 \
  || { cat "$work/resume-ref.log"; fail "the one-process run with checkpoints failed"; }
# In a session of its own, so that the kill takes mpirun and its ranks together.
setsid "$mpirun" --oversubscribe -np 2 "$anvil" run "$src/cases/plate_wave.yaml" --out "$work/resume" "${options[@]}" \
  >"$work/resume-killed.log" 2>&1 &
pid=$!
rows() { if [ -f "$work/resume/history.csv" ]; then wc -l <"$work/resume/history.csv"; else echo 0; fi; }
for _ in $(seq 1 3000); do
  [ -f "$work/resume/checkpoint.bin" ] && [ "$(rows)" -ge 5 ] && break
  kill -0 "$pid" 2>/dev/null || break
  sleep 0.01
done
kill -9 -- "-$pid" 2>/dev/null || fail "the 2-rank run ended before it could be killed"
wait "$pid" 2>/dev/null || true
for _ in $(seq 1 200); do pgrep -s "$pid" >/dev/null || break; sleep 0.05; done
pgrep -s "$pid" >/dev/null && fail "ranks of the killed run are still running"
[ -f "$work/resume/summary.json" ] && fail "a killed run has no summary yet"
ranks 3 "$anvil" run --resume "$work/resume" >"$work/resume.log" 2>&1 || { cat "$work/resume.log"; fail "the resume on 3 ranks failed"; }
grep -q "resumed from the checkpoint at step" "$work/resume.log" || fail "the resume does not say where it started"
compare plate_wave_resumed "$work/resume-ref" "$work/resume" 3 resumed

# And a one-process run's checkpoint resumed on 2 ranks.
"$anvil" run "$src/cases/plate_wave.yaml" --out "$work/resume1" "${options[@]}" >"$work/resume1-killed.log" 2>&1 &
pid=$!
for _ in $(seq 1 3000); do
  [ -f "$work/resume1/checkpoint.bin" ] && [ "$(wc -l <"$work/resume1/history.csv")" -ge 5 ] && break
  kill -0 "$pid" 2>/dev/null || break
  sleep 0.01
done
kill -9 "$pid" 2>/dev/null || fail "the one-process run ended before it could be killed"
wait "$pid" 2>/dev/null || true
ranks 2 "$anvil" run --resume "$work/resume1" >"$work/resume1.log" 2>&1 || { cat "$work/resume1.log"; fail "the resume on 2 ranks failed"; }
compare plate_wave_resumed_from_one "$work/resume-ref" "$work/resume1" 2 resumed
echo "resume: a 2-rank run's checkpoint resumed on 3 ranks, a one-process run's on 2: the uninterrupted files"
