#!/usr/bin/env bash
# `anvil run` killed with kill -9 after a checkpoint, then `anvil run --resume`, gives the
# same files byte for byte as the uninterrupted run: every frame, series.pvd, history.csv,
# scene.resolved.yaml, and summary.json except its wall-clock fields (wall_seconds, stepping_wall_seconds,
# particle_steps_per_second). Then the ways a resume must be refused, each with exit code 2,
# a message naming the checkpoint, and the folder left as it was.
# Usage: resume_run.sh ANVIL SCENE WORK_DIR
set -euo pipefail
anvil=$1 scene=$2 work=$3
rm -rf "$work"
mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }
# Checkpoints every 25 us of simulated time, frames every 10 us. The first kill comes after
# the frame at 30 us, past the checkpoint at 25 us, so the resume has rows and frames to drop;
# the resumed run is killed again after the frame at 60 us and resumed from its own
# checkpoint at 50 us. Two resume points: a state left out of the checkpoint may happen to
# be rebuilt identically at one of them (the neighbour list is rebuilt every few steps).
options=(--threads 1 --end-time 80e-6 --checkpoint-interval 25e-6)

"$anvil" run "$scene" --out "$work/reference" "${options[@]}" >"$work/reference.log" 2>&1 \
  || { cat "$work/reference.log"; fail "the reference run failed"; }

lines() { if [ -f "$work/run/history.csv" ]; then wc -l <"$work/run/history.csv"; else echo 0; fi; }
kill_after() {  # kill_after LINES LOG ARGS...: anvil run ARGS, killed with -9 once history.csv
  local want=$1 log=$2   # has LINES lines and a checkpoint exists
  shift 2
  "$anvil" run "$@" >"$log" 2>&1 &
  local pid=$!
  for _ in $(seq 1 3000); do
    [ -f "$work/run/checkpoint.bin" ] && [ "$(lines)" -ge "$want" ] && break
    kill -0 "$pid" 2>/dev/null || break
    sleep 0.01
  done
  kill -9 "$pid" 2>/dev/null || fail "the run ended before it could be killed; see $log"
  wait "$pid" 2>/dev/null || true
}
# Header and frames at 0, 10, 20 and 30 us: 5 lines.
kill_after 5 "$work/run.log" "$scene" --out "$work/run" "${options[@]}"
[ -f "$work/run/summary.json" ] && fail "a killed run has no summary yet"
killed_rows=$(($(lines) - 1))
# Frames up to 60 us: 8 lines.
kill_after 8 "$work/resume1.log" --resume "$work/run"
grep -q "resumed from the checkpoint at step" "$work/resume1.log" || fail "the resume does not say where it started"
killed_again_rows=$(($(lines) - 1))

"$anvil" run --resume "$work/run" >"$work/resume.log" 2>&1 || { cat "$work/resume.log"; fail "the resume failed"; }
steps=$(grep -o "resumed from the checkpoint at step [0-9]*" "$work/resume1.log" "$work/resume.log" | grep -o "[0-9]*$" | tr '\n' ' ')

python3 - "$work/reference" "$work/run" "$killed_rows" "$killed_again_rows" "$steps" <<'PY'
import json, os, sys
reference, resumed = sys.argv[1], sys.argv[2]
killed_rows, killed_again_rows, steps = int(sys.argv[3]), int(sys.argv[4]), sys.argv[5].split()

def files(root):
    return sorted(os.path.relpath(os.path.join(d, f), root) for d, _, fs in os.walk(root) for f in fs)

# The checkpoint is the one file that may differ: it records the wall time spent so far.
ours, theirs = files(reference), files(resumed)
assert ours == theirs, f"different files:\n  reference {ours}\n  resumed   {theirs}"
wall_clock = {"wall_seconds", "stepping_wall_seconds", "particle_steps_per_second"}
compared = 0
for name in ours:
    a, b = (open(os.path.join(root, name), "rb").read() for root in (reference, resumed))
    if name == "checkpoint.bin":
        continue
    if name == "summary.json":
        ja, jb = json.loads(a), json.loads(b)
        assert set(ja) == set(jb), (set(ja) ^ set(jb))
        for key in ja:
            if key not in wall_clock:
                assert ja[key] == jb[key], f"summary.json '{key}': {ja[key]} vs {jb[key]}"
    else:
        assert a == b, f"{name} differs from the uninterrupted run's"
    compared += 1
rows = len(open(os.path.join(reference, "history.csv")).read().splitlines()) - 1
assert killed_rows < killed_again_rows < rows, "a kill came after the run had written all its rows"
assert len(steps) == 2 and int(steps[0]) < int(steps[1]), f"resumed at steps {steps}"
print(f"identical: {compared} files ({rows} history rows; killed after {killed_rows} and "
      f"{killed_again_rows} rows, resumed at steps {steps[0]} and {steps[1]})")
PY

# ---- refusals: exit code 2, the checkpoint named, nothing in the folder changed ----------
snapshot() { (cd "$1" && find . -type f -print0 | sort -z | xargs -0 -r sha1sum); }
refused() {  # refused EXPECTED_TEXT DIR ARGS...
  local expected=$1 dir=$2
  shift 2
  local before code=0
  before=$(snapshot "$dir")
  "$anvil" run "$@" >"$work/refused.out" 2>"$work/refused.err" || code=$?
  [ "$code" -eq 2 ] || { cat "$work/refused.err"; fail "anvil run $* gave exit code $code, expected 2"; }
  grep -q -- "$expected" "$work/refused.err" || { cat "$work/refused.err"; fail "anvil run $*: no '$expected'"; }
  grep -q -- "$dir/checkpoint.bin" "$work/refused.err" || { cat "$work/refused.err"; fail "the message does not name the checkpoint"; }
  if grep -E -q "terminate called|Segmentation|Aborted|std::" "$work/refused.err"; then fail "anvil run $* crashed"; fi
  [ "$before" = "$(snapshot "$dir")" ] || fail "anvil run $* changed $dir"
}
refused "is of another scene" "$work/run" --resume "$work/run" --end-time 100e-6
refused "is of another scene" "$work/run" "$scene" --resume "$work/run" --spacing-factor 2

cp -r "$work/run" "$work/truncated"
truncate -s 5000 "$work/truncated/checkpoint.bin"
refused "is truncated" "$work/truncated" --resume "$work/truncated"

cp -r "$work/run" "$work/corrupt"
python3 -c "import sys; f = open(sys.argv[1], 'r+b'); f.seek(4000); b = f.read(1); f.seek(4000); f.write(bytes([b[0] ^ 0x10]))" "$work/corrupt/checkpoint.bin"
refused "is corrupt" "$work/corrupt" --resume "$work/corrupt"

mkdir -p "$work/empty"
refused "cannot be opened" "$work/empty" --resume "$work/empty"
echo "refusals: changed scene, changed options, truncated, corrupt, missing"
