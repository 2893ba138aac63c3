#!/usr/bin/env python3
"""A scene too large for the memory or the disk is refused before anything large is made,
through the real command line, `anvil estimate` answers for it from a sample, and the
predicted peak memory of two smaller scenes (2-D and 3-D) matches the runs' measured one.

    memory_and_disk.py ANVIL SOURCE_DIR WORK_DIR

The large scene is the paper's case 3.1 (cases/plate_wave.yaml) at spacing 0.025 mm:
400 mm x 30 mm / 0.025^2 = 1.92e7 particles, about 28 GB at the 1.46 kB per particle of
2-D (tests/bench/results.md, full physics). Every command on it runs with its address space limited to
4 GB, so that, were it to fill the body and build the solver, it would fail rather than
take the machine's memory; and it must stay below 400 MB resident at its peak, less than
the 1.92e7 particles' positions and volumes alone (32 bytes each: 614 MB).
"""
import json
import os
import pathlib
import re
import resource
import shutil
import subprocess
import sys
import time

anvil, source, work = sys.argv[1], pathlib.Path(sys.argv[2]), pathlib.Path(sys.argv[3])
shutil.rmtree(work, ignore_errors=True)
work.mkdir(parents=True)
failures = []


def check(condition, what):
    print(("ok: " if condition else "FAIL: ") + what)
    if not condition:
        failures.append(what)


def scene_copy(name, spacing=None, interval=None):
    """cases/plate_wave.yaml with another spacing or output interval, its mesh path absolute."""
    text = (source / "cases/plate_wave.yaml").read_text()
    text = text.replace("../meshes/wave_surface.obj", str(source / "meshes/wave_surface.obj"))
    if spacing is not None:
        text, n = re.subn(r"spacing: 3\.3333333333", f"spacing: {spacing}", text)
        assert n == 1, "cases/plate_wave.yaml: this test replaces its one 'spacing: 3.3333333333'"
    if interval is not None:
        text, n = re.subn(r"interval: 10\.0e-6", f"interval: {interval}", text)
        assert n == 1, "cases/plate_wave.yaml: this test replaces its one 'interval: 10.0e-6'"
    path = work / f"{name}.yaml"
    path.write_text(text)
    return path


def limit_resources():
    resource.setrlimit(resource.RLIMIT_AS, (4 << 30, 4 << 30))
    # A build that does not refuse (the run with too many frames would write until the disk
    # is full) is stopped after two minutes of CPU.
    resource.setrlimit(resource.RLIMIT_CPU, (120, 120))


def run(*args):
    """Exit code, stdout, stderr, peak resident MB and wall seconds of `anvil ARGS`."""
    start = time.monotonic()
    with open(work / "stdout", "w+") as out, open(work / "stderr", "w+") as err:
        p = subprocess.Popen([anvil, *map(str, args)], stdout=out, stderr=err, preexec_fn=limit_resources)
        _, status, usage = os.wait4(p.pid, 0)
        wall = time.monotonic() - start
        out.seek(0), err.seek(0)
        return os.waitstatus_to_exitcode(status), out.read(), err.read(), usage.ru_maxrss / 1024, wall


crash_signs = ("terminate called", "bad_alloc", "Segmentation", "Aborted", "core dumped")
big = scene_copy("plate_wave_fine", spacing=0.025)
line = re.compile(r"scene plate_wave needs about ([0-9.]+) GB \(1\.92e\+07 particles x ([0-9.]+) kB\) "
                  r"but 8\.0 GB are available \(--memory-limit\): use --spacing-factor ([0-9.]+) "
                  r"\(about ([0-9.]+) GB\) or a machine with more memory")

for command in (["check"], ["run", "--out", work / "big_run"], ["estimate", "--json"]):
    code, out, err, peak, wall = run(*command, big, "--memory-limit", "8G")
    name = command[0]
    print(f"anvil {name}: exit {code} in {wall:.2f} s, peak resident {peak:.0f} MB\n  {err.strip()}")
    check(code == 2, f"{name} refuses the 1.92e7-particle scene with exit code 2")
    check(not any(s in err for s in crash_signs), f"{name} does not crash")
    refusal = [l for l in err.splitlines() if line.fullmatch(l)]
    check(len(refusal) == 1 and len(err.strip().splitlines()) == 1,
          f"{name} prints one line: needed, available, what to do")
    if refusal:
        needed, per_particle, factor, then = map(float, line.fullmatch(refusal[0]).groups())
        # 1.57 kB per particle measured: the peak resident memory of runs of this scene at
        # 1.08e5 and 4.32e5 particles (225 and 733 MB, docs/performance.md, Memory
        # prediction), their difference over the particles'; the sample's within 25 %.
        check(1.57 * 0.75 < per_particle < 1.57 * 1.25, f"{name}: {per_particle} kB per particle (1.57)")
        check(abs(needed - 1.92e7 * per_particle * 1e3 / 1e9) < 0.05 * needed, f"{name}: needed = particles x bytes")
        check(then < 8.0, f"{name}: the suggested --spacing-factor {factor} fits 8 GB ({then} GB)")
    check(peak < 400, f"{name} placed no particle: {peak:.0f} MB resident at its peak")
    if name == "run":
        check(not (work / "big_run").exists(), "run wrote nothing")
    if name == "estimate":
        e = json.loads(out)
        # A box's lattice holds exactly its area over spacing^2 (16000 x 1200).
        check(abs(e["particles"] - 1.92e7) < 1e-6 * 1.92e7, f"estimate: {e['particles']:.4g} particles (1.92e7)")
        print(f"  estimate answered in {wall:.2f} s from {e['sample_particles']:.0f} sample particles")

# A body filled from a mesh is counted from a coarse fill of it: meshes/sphere.obj (R 50 mm,
# 5120 triangles, whose volume is 0.3 % below the sphere's) at spacing 0.2 mm, 6.5e7
# particles (2.1 GB of positions and volumes alone). Within 3 % of the sphere's volume over
# spacing^3: the sample's lattice of about 1e4 particles misses up to 2 % at the surface.
ball = work / "mesh_ball.yaml"
ball.write_text(f"""name: mesh_ball
dimension: 3
units: mm
time: {{end: 1.0e-6}}
output: {{interval: 1.0e-6}}
materials:
  steel: {{density: 7850, shear_modulus: 77.0e9, eos: {{type: linear, bulk_modulus: 160.0e9}},
          strength: {{type: elastic}}}}
bodies:
  ball:
    material: steel
    shape: {{type: mesh, file: {source / "meshes/sphere.obj"}, units: mm}}
    spacing: 0.2
""")
code, out, err, peak, wall = run("estimate", ball, "--json", "--memory-limit", "1T")
exact = 4 / 3 * 3.141592653589793 * 50**3 / 0.2**3
e = json.loads(out) if code == 0 else {"particles": 0, "sample_particles": 0}
print(f"anvil estimate (mesh ball): exit {code} in {wall:.2f} s, {e['particles']:.4g} particles "
      f"({e['particles'] / exact - 1:+.2%}) from {e['sample_particles']:.0f}, peak resident {peak:.0f} MB {err}")
check(code == 0 and abs(e["particles"] / exact - 1) < 0.03, "estimate counts a mesh-filled body within 3 %")
check(peak < 400, f"estimate placed no particle in the mesh: {peak:.0f} MB resident at its peak")

# With room for it, check passes it (the sample alone is built), naming the memory.
code, out, err, peak, wall = run("check", big, "--memory-limit", "1T", "--spacing-factor", "4")
check(code == 0 and "memory: about" in out, f"check passes the scene at --spacing-factor 4 with 1 TB: {err}")

# A run whose frames cannot fit the disk: frames so many that even at 1 kB each (the
# plate's 1080 particles write about 100 kB a frame) they are 100 times the free space.
free = shutil.disk_usage(work).free
frames = 100 * free / 1e3
many = scene_copy("plate_wave_many_frames", interval=f"{120e-6 / frames:.6g}")
code, out, err, peak, wall = run("run", many, "--out", work / "many_frames")
print(f"anvil run (many frames): exit {code} in {wall:.2f} s\n  {err.strip()}")
check(code == 2, "run refuses output larger than the free disk space with exit code 2")
check(re.search(r"the run would write at least [0-9.e+]+ GB into .*many_frames .* but its disk has "
                r"[0-9.e+]+ GB free: write fewer frames", err) is not None and len(err.strip().splitlines()) == 1,
      "one line: the output, the free space, what to do")
check(not (work / "many_frames").exists(), "run wrote nothing")

# The predicted peak against the measured one: case 3.1 at 1.08e5 particles (extrapolated
# fivefold from the sample) for 0.2 us, and the 3-D Taylor bar (1.07e4 particles, its own
# sample) for 1 us, 50 steps into the impact. Within 25 %: +11 % and -11 % seen
# (docs/performance.md, Memory prediction; a scene this small has a fixed part of its own
# that grows with the run).
for scene, factor, end in (("cases/plate_wave.yaml", 0.1, 2e-7), ("cases/validation/taylor_copper_190.yaml", 1, 1e-6)):
    code, out, err, peak, wall = run("estimate", source / scene, "--json", "--spacing-factor", factor,
                                     "--calibration", 0.1)
    e = json.loads(out)
    predicted = e["memory_bytes"] / 1e6
    code, out, err, peak, wall = run("run", source / scene, "--spacing-factor", factor, "--end-time", end,
                                     "--out", work / "measured")
    print(f"{scene} x {factor}: {e['particles']:.4g} particles, predicted {predicted:.1f} MB, "
          f"measured {peak:.1f} MB ({predicted / peak - 1:+.1%})")
    check(code == 0 and abs(predicted / peak - 1) < 0.25, f"{scene}: the predicted peak within 25 % of the run's")

if failures:
    sys.exit(f"{len(failures)} failed")
shutil.rmtree(work, ignore_errors=True)
