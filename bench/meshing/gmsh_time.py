#!/usr/bin/python3
"""Meshing time of Cook's membrane at run time (gmsh API inside vbe)
against the gmsh command line, at the sizes the repository ships as .msh
(N = 2 ... 32; the plane membrane and the 3D slab).

Inside vbe: `vbe validate` of the scene with Mesh/File = the .geo and
Geometry numbers N = n, under `strace -f -e trace=clone,wait4`: the time
from the fork of the gmsh child on rank 0 to the parent's wait4 returning
is the whole of meshing at run time (gmsh::initialize, open, mesh, write
the .msh; reading the text back costs less than a millisecond). The whole
`vbe validate` wall time is too noisy on a shared machine to take the
difference of two runs. By hand: the wall time of `gmsh -2|-3 -format msh22
-setnumber N n file.geo -o x.msh`, which also loads gmsh's libraries (vbe
has them loaded at start; `gmsh --version` measures that start alone).
Minimum of --repeat runs; one thread each.

    /usr/bin/python3 bench/meshing/gmsh_time.py --vbe build/vbe
"""

import argparse
import os
import re
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(
    os.path.abspath(__file__))))


def wall(command, repeat):
    best = float("inf")
    for _ in range(repeat):
        start = time.perf_counter()
        result = subprocess.run(command, capture_output=True, text=True)
        best = min(best, time.perf_counter() - start)
        if result.returncode != 0:
            sys.exit("%s failed: %s" % (" ".join(command), result.stderr))
    return best


def child_seconds(trace):
    """Fork to wait4 of the one child the parent waits for (gmsh's)."""
    forked, waited = {}, {}
    for line in open(trace):
        fields = line.split(None, 2)
        if len(fields) < 3:
            continue
        stamp, call = float(fields[1]), fields[2]
        done = re.search(r"= (\d+)$", call.strip())
        if call.startswith("clone(") and done:
            forked[int(done.group(1))] = stamp
        elif ("wait4(" in call or "wait4 resumed" in call) and done:
            waited[int(done.group(1))] = stamp
    spans = [waited[p] - forked[p] for p in waited if p in forked]
    if len(spans) != 1:
        sys.exit("%s: expected one waited-for child, found %d" %
                 (trace, len(spans)))
    return spans[0]


def inside_vbe(command, trace, repeat):
    best = float("inf")
    for _ in range(repeat):
        result = subprocess.run(
            ["strace", "-f", "-qq", "--seccomp-bpf", "-ttt", "-e",
             "trace=clone,wait4", "-o", trace] + command,
            capture_output=True, text=True)
        if result.returncode != 0:
            sys.exit("%s failed: %s" % (" ".join(command), result.stderr))
        best = min(best, child_seconds(trace))
    return best


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--vbe", required=True)
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--sizes", default="2,4,8,16,32")
    args = parser.parse_args()
    work = tempfile.mkdtemp(prefix="vbe_gmsh_time_")
    start_up = wall(["gmsh", "--version"], args.repeat)
    print("| scene | N | cells | gmsh inside vbe (s) | gmsh command line (s) |")
    print("|---|---|---|---|---|")
    for scene, dim in (("cooks_membrane", 2), ("cooks_membrane_slab", 3)):
        prm = os.path.join(ROOT, "parameters", scene + ".prm")
        geometry = os.path.join(ROOT, "meshes", scene + ".geo")
        for n in [int(x) for x in args.sizes.split(",")]:
            run_geo = [args.vbe, "validate", prm, "--set",
                       "Mesh/File=" + geometry, "--set",
                       "Mesh/Geometry numbers=N = %d" % n, "--set",
                       "Discretization/Assembly threads=1"]
            cli = ["gmsh", "-%d" % dim, "-format", "msh22", "-setnumber",
                   "N", str(n), geometry, "-o", os.path.join(work, "x.msh")]
            t_vbe = inside_vbe(run_geo, os.path.join(work, "trace"),
                               args.repeat)
            t_cli = wall(cli, args.repeat)
            # one layer of hexahedra in the slab
            print("| %s | %d | %d | %.3f | %.3f |"
                  % (scene, n, n * n, t_vbe, t_cli), flush=True)
    print("\n`gmsh --version` (the command line's start: loading gmsh and "
          "OpenCASCADE): %.3f s" % start_up)


if __name__ == "__main__":
    main()
