#!/usr/bin/python3
"""The long fuzz run: tests/scenes/check_fuzz.py with many more cases and
another seed than ctest's (120 cases, seed 2026). Prints the tally of exit
codes; any crash, hang or malformed error fails with its case kept.

    /usr/bin/python3 bench/fuzz/run.py [--count 2000] [--seed 7] [--scene parameters/default.prm]
"""
import argparse
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--count", type=int, default=2000)
    parser.add_argument("--seed", type=int, default=7)
    parser.add_argument("--vbe", default=os.path.join(ROOT, "build", "vbe"))
    parser.add_argument("--work-dir", default="/tmp/vbe_fuzz")
    parser.add_argument("--scene", default=os.path.join(ROOT, "parameters", "default.prm"),
                        help="the scene to mutate")
    args = parser.parse_args()
    sys.exit(subprocess.call([
        "/usr/bin/python3", os.path.join(ROOT, "tests", "scenes", "check_fuzz.py"),
        "--vbe", args.vbe, "--scene", os.path.abspath(args.scene),
        "--work-dir", args.work_dir, "--count", str(args.count),
        "--seed", str(args.seed)]))


if __name__ == "__main__":
    main()
