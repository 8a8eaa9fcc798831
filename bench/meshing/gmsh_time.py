#!/usr/bin/python3
"""Meshing time of Cook's membrane at run time (gmsh API inside vbe)
against the gmsh command line, at the sizes the repository ships as .msh
(N = 2 ... 32; the plane membrane and the 3D slab).

For each N: the wall time of `vbe validate` on the scene with its .geo
(Geometry numbers N = n: vbe meshes it) and with the shipped .msh (vbe
reads it), and of `gmsh -2|-3 -format msh22 -setnumber N n file.geo -o
x.msh`. The difference of the two vbe times is what meshing at run time
costs inside vbe (fork, gmsh, the .msh text read back); gmsh's time is the
same work by hand. Minimum of --repeat runs; one rank, one thread each.

    /usr/bin/python3 bench/meshing/gmsh_time.py --vbe build/vbe
"""

import argparse
import os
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


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--vbe", required=True)
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--sizes", default="2,4,8,16,32")
    args = parser.parse_args()
    work = tempfile.mkdtemp(prefix="vbe_gmsh_time_")
    threads = ["--set", "Discretization/Assembly threads=1"]
    print("| scene | N | cells | vbe validate, .geo (s) | vbe validate, "
          ".msh (s) | meshing inside vbe (s) | gmsh command line (s) |")
    print("|---|---|---|---|---|---|---|")
    for scene, geo, dim in (("cooks_membrane", "cooks_membrane", 2),
                            ("cooks_membrane_slab", "cooks_membrane_slab", 3)):
        prm = os.path.join(ROOT, "parameters", scene + ".prm")
        geometry = os.path.join(ROOT, "meshes", geo + ".geo")
        for n in [int(x) for x in args.sizes.split(",")]:
            msh = os.path.join(ROOT, "meshes", "%s_%d.msh" % (geo, n))
            run_geo = [args.vbe, "validate", prm, "--set",
                       "Mesh/File=" + geometry, "--set",
                       "Mesh/Geometry numbers=N = %d" % n] + threads
            run_msh = [args.vbe, "validate", prm, "--set",
                       "Mesh/File=" + msh] + threads
            cli = ["gmsh", "-%d" % dim, "-format", "msh22", "-setnumber",
                   "N", str(n), geometry, "-o", os.path.join(work, "x.msh")]
            t_geo, t_msh = wall(run_geo, args.repeat), wall(run_msh, args.repeat)
            t_cli = wall(cli, args.repeat)
            cells = n * n  # one layer of hexahedra in the slab
            print("| %s | %d | %d | %.3f | %.3f | %.3f | %.3f |"
                  % (scene, n, cells, t_geo, t_msh, t_geo - t_msh, t_cli),
                  flush=True)


if __name__ == "__main__":
    main()
