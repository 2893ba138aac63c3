#!/usr/bin/env bash
# A distributed run reads each mesh file once, in one process: `anvil run` over 3 ranks,
# traced by strace, on a scene whose body is filled from one mesh and whose target is
# another. Every open of either file must come from the same process, one of the 3 anvil
# ranks, and there must be as many as one `anvil mesh FILE` makes (the readers open a file
# more than once: a check of its syntax, then assimp). Then the same count for one process.
# Usage: mesh_read_once.sh MPIRUN ANVIL SOURCE_DIR WORK_DIR STRACE
set -euo pipefail
mpirun=$1 anvil=$2 src=$3 work=$4 strace=$5
rm -rf "$work"
mkdir -p "$work"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
fail() { echo "FAIL: $*"; exit 1; }

cat > "$work/scene.yaml" <<SCENE
name: read_once
dimension: 3
units: mm
time: {end: 1.0e-6}
output: {interval: 1.0e-6}
materials:
  copper:
    density: 8930
    shear_modulus: 47.0e9
    eos: {type: mie_gruneisen, c0: 3940, s: 1.49, gamma0: 1.96}
    strength: {type: perfectly_plastic, yield_stress: 250.0e6}
bodies:
  ball:
    material: copper
    shape: {type: mesh, file: $src/meshes/sphere.obj, units: mm, translation: [0, 60, 0]}
    spacing: 10
    velocity: [0, -100, 0]
targets:
  anvil:
    shape: {type: mesh, file: $src/meshes/flat_anvil.stl, units: mm}
effects:
  energy: true
  contact: true
SCENE

"$strace" -f -qq -e trace=execve,openat -o "$work/trace" \
  "$mpirun" --oversubscribe -np 3 "$anvil" run "$work/scene.yaml" --out "$work/run" --threads 1 > "$work/log" \
  || { cat "$work/log"; fail "the traced run failed"; }
[ -f "$work/run/summary.json" ] || fail "the run wrote no summary"
ranks=$(grep -F "execve(\"$anvil\"" "$work/trace" | grep -v ENOENT | awk '{print $1}' | sort -u)
[ "$(echo "$ranks" | wc -l)" -eq 3 ] || fail "expected 3 anvil processes in the trace, found: $ranks"
for mesh in sphere.obj flat_anvil.stl; do
  readers=$(grep -F "/meshes/$mesh\"" "$work/trace" | grep openat | grep -v ENOENT | awk '{print $1}' | sort -u)
  [ -n "$readers" ] || fail "no process opened $mesh"
  [ "$(echo "$readers" | wc -l)" -eq 1 ] || fail "$mesh was opened by several processes: $(echo $readers)"
  echo "$ranks" | grep -qx "$readers" || fail "$mesh was opened by process $readers, not an anvil rank"
  "$strace" -f -qq -e trace=openat -o "$work/one_read" "$anvil" mesh "$src/meshes/$mesh" > /dev/null
  once=$(grep -F "/meshes/$mesh\"" "$work/one_read" | grep -vc ENOENT)
  opens=$(grep -F "/meshes/$mesh\"" "$work/trace" | grep openat | grep -vc ENOENT)
  [ "$opens" -eq "$once" ] || fail "$mesh was opened $opens times in the run; one read opens it $once times"
  echo "$mesh: opened $opens times, as one read does, all by process $readers"
done
# One process reads each once too (the estimate's samples and the scene share the read).
"$strace" -f -qq -e trace=openat -o "$work/one_process" "$anvil" run "$work/scene.yaml" --out "$work/run1" \
  --threads 1 > /dev/null 2>&1 || fail "the one-process run failed"
for mesh in sphere.obj flat_anvil.stl; do
  opens=$(grep -F "/meshes/$mesh\"" "$work/one_process" | grep -vc ENOENT)
  "$strace" -f -qq -e trace=openat -o "$work/one_read" "$anvil" mesh "$src/meshes/$mesh" > /dev/null
  once=$(grep -F "/meshes/$mesh\"" "$work/one_read" | grep -vc ENOENT)
  [ "$opens" -eq "$once" ] || fail "one process opened $mesh $opens times; one read opens it $once times"
done
echo "PASS: each mesh read once, by one of the 3 ranks, and once by one process"
