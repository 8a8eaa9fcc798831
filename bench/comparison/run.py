#!/usr/bin/python3
"""Writes the committed backend comparisons doc/results/compare_* (doc/comparison.md).

    /usr/bin/python3 bench/comparison/run.py                 # all three
    /usr/bin/python3 bench/comparison/run.py --only large_dt
    /usr/bin/python3 bench/comparison/run.py --vbe build/vbe --repeats 5

For each scene parameters/compare_<name>.prm (default, large_dt, contact)
it runs, from the repository root,

    build/vbe compare parameters/compare_<name>.prm
        --set Comparison/Directory=<repo>/doc/results/compare_<name>
        --set Comparison/Repeats=3
        --set Output/Directory=<repo>/output/bench_comparison/<name>

one scene at a time, vbe's output shown as it runs. `vbe compare` writes
comparison.csv, comparison_history.csv, comparison.md and comparison.png
(scripts/plot_comparison.py) into the Comparison directory; the variants'
own runs go under Output/Directory. A plain `vbe compare SCENE` writes to
<Output/Directory>/comparison instead, never into doc/. Standard library
only; the binary is $VBE or --vbe (default build/vbe).
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
import vbe_bench as vb  # noqa: E402
from vbe_bench import vt  # noqa: E402

NAMES = ("default", "large_dt", "contact")


def command(vbe, name, repeats):
    """The `vbe compare` of scene compare_<name> into doc/results/compare_<name>."""
    return vt.vbe_command(vbe, "compare", f"parameters/compare_{name}.prm", [
        "Comparison/Directory=" + os.path.join(vt.ROOT, "doc", "results",
                                               "compare_" + name),
        "Comparison/Repeats=%d" % repeats,
        "Output/Directory=" + os.path.join(vt.ROOT, "output", "bench_comparison",
                                           name)])


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--only", choices=NAMES,
                        help="one scene (parameters/compare_NAME.prm)")
    parser.add_argument("--vbe", default=vb.VBE,
                        help="the vbe binary (default $VBE or build/vbe)")
    parser.add_argument("--repeats", type=int, default=3,
                        help="runs per variant; the fastest is kept (default 3)")
    args = parser.parse_args(argv)
    vbe = os.path.abspath(args.vbe)
    failed = []
    for name in [args.only] if args.only else NAMES:
        cmd = command(vbe, name, args.repeats)
        print("running: " + " ".join(vt.quote(c) for c in cmd) +
              "   (in %s)" % vt.ROOT, flush=True)
        code = vt.spawn(cmd, cwd=vt.ROOT).wait()
        if code != 0:
            print(f"compare_{name}: vbe exited with {code}", flush=True)
            failed.append(name)
    if failed:
        sys.exit("failed: " + ", ".join(failed))


if __name__ == "__main__":
    main(sys.argv[1:])
