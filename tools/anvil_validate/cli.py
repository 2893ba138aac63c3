"""The command line of tools/validate (its docstring has the usage)."""
import argparse, os, subprocess, sys

from . import ROOT, SCENES
from .cases import CASES
from .report import DocError, kept_head, write_outline_doc, write_results
from .rows import judge, kept_rows
from .runs import Run, SceneError


def parse(argv):
    ap = argparse.ArgumentParser(prog="tools/validate")
    ap.add_argument("--anvil", default=os.path.join(ROOT, "build", "src", "anvil"))
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--case", action="append", choices=list(CASES), metavar="NAME",
                    help="one of: " + ", ".join(CASES) + " (repeatable; default all)")
    ap.add_argument("--out", default=os.path.join(ROOT, "out", "validation"))
    ap.add_argument("--results")
    ap.add_argument("--docs", help="where the outline comparison goes (validation.md, images/); "
                    "default docs/ for the repository's table, else the --results folder")
    ap.add_argument("--no-run", action="store_true", help="check existing runs in --out")
    ap.add_argument("--anvil-arg", dest="anvil_args", action="append", default=[],
                    help="passed to anvil run, e.g. --anvil-arg=--threads=1")
    return ap.parse_args(argv)


def run_case(case, a):
    """The rows of one case; a scene case is run first unless --no-run. RuntimeError when a
    run fails."""
    tol = case.quick if a.quick else case.full
    if case.study:
        return [judge(case.name, m) for m in case.check(case.name, a, tol)]
    out = os.path.join(a.out, case.name + ("_quick" if a.quick else ""))
    scene = os.path.join(SCENES, case.name + ".yaml")
    if not a.no_run:
        cmd = [a.anvil, "run", scene, "--out", out]
        if a.quick:
            cmd += ["--spacing-factor", str(case.quick_factor)]
            if case.quick_end_time is not None:
                cmd += ["--end-time", repr(case.quick_end_time)]
        cmd += a.anvil_args
        print("running:", " ".join(cmd), flush=True)
        p = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        if p.returncode != 0:
            sys.stderr.write(p.stderr[-2000:])
            raise RuntimeError(f"anvil run failed ({p.returncode})")
    run = Run(out)
    # a run coarser than its scene (--quick, or checked with --no-run) says so in the table
    factor = run.spacing_factor(scene)
    label = case.name if abs(factor - 1) < 1e-9 else f"{case.name} (spacing x{factor:g})"
    return [judge(label, m) for m in case.check(case.name, run, tol)]


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    a = parse(argv)
    names = a.case or list(CASES)
    results_dir = a.results or (a.out if a.quick else SCENES)
    # the repository's docs/ by default only with the repository's table
    docs = a.docs or (os.path.join(ROOT, "docs") if results_dir == SCENES else results_dir)
    try:
        kept_head(os.path.join(docs, "validation.md"))  # refused before the runs, not after
    except DocError as e:
        print(e)
        return 2
    ran = []  # the exit status is that of the cases run now
    for name in names:
        try:
            ran += run_case(CASES[name], a)
        except (RuntimeError, SceneError) as e:
            print(f"{name}: {e}")
            return 2
    os.makedirs(results_dir, exist_ok=True)
    try:
        table = kept_rows(os.path.join(results_dir, "results.csv"), names) + ran
    except ValueError as e:
        print(e)
        return 2
    write_results(results_dir, table, a.quick)
    try:
        write_outline_doc(table, a.out, a.quick, names, argv, docs)
    except DocError as e:
        print(e)
        return 2
    for row in table:
        ref = "-" if row.reference is None else f"{row.reference:.4g}"
        print(f"{row.case:18s} {row.quantity:55s} ref {ref:>10s} got {row.measured:10.4g} "
              f"{'info' if row.tolerance.startswith('info') else 'pass' if row.passed else 'FAIL'}")
    return 0 if all(r.passed for r in ran) else 1
