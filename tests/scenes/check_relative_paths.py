#!/usr/bin/python3
"""scene_relative_paths: a relative path in a scene means a path from the
scene file's folder, read or written, wherever vbe is run from (issue 29,
item 6; the rule: doc/parameters.md's first section).

The scene lives in work/scenes/, its mesh in work/meshes/ (Mesh/File =
../meshes/square.msh, a gmsh mesh written here), and vbe runs in
work/elsewhere/. Checks

  * `vbe run` reads the mesh and writes into work/scenes/out
    (Output/Directory = out), and nothing into work/elsewhere/;
  * `--set Output/Directory=out2` follows the same rule: work/scenes/out2;
  * `vbe sweep` writes its tables into work/scenes/tables
    (Sweep/Directory = tables);
  * an absolute Output/Directory is used as it is;
  * the copy out/parameters.prm, run from yet another folder, reads the
    same mesh and writes into the same folder (the copy pins the resolved
    paths), with the same probes.csv.
"""

import os
import sys

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import scene_common as sc  # noqa: E402

# A unit square of 2 x 2 quadrilaterals, gmsh 2.2 format; physical line 1
# at x = 0 (clamped), 2 at x = 1 (the traction), material 0.
MESH = """$MeshFormat
2.2 0 8
$EndMeshFormat
$Nodes
9
1 0 0 0
2 0.5 0 0
3 1 0 0
4 0 0.5 0
5 0.5 0.5 0
6 1 0.5 0
7 0 1 0
8 0.5 1 0
9 1 1 0
$EndNodes
$Elements
8
1 1 2 1 1 1 4
2 1 2 1 1 4 7
3 1 2 2 2 3 6
4 1 2 2 2 6 9
5 3 2 0 1 1 2 5 4
6 3 2 0 1 2 3 6 5
7 3 2 0 1 4 5 8 7
8 3 2 0 1 5 6 9 8
$EndElements
"""

SCENE = """set Dimension = 2
subsection Mesh
  set Source = file
  set File = ../meshes/square.msh
end
subsection Materials
  subsection Material 0
    set Model = neo_hookean
    set Young's modulus = 1e5
    set Poisson's ratio = 0.3
    set Density = 1000
  end
end
subsection Boundary conditions
  set Clamped boundary ids = 1
end
subsection Loads
  subsection Traction
    set Boundary ids = 2
    set Traction = 1e3*t; 0
  end
end
subsection Time
  set Quasi-static = true
  set Time step = 0.5
  set End time = 1
end
subsection Output
  set Directory = out
  set Quiet = true
  set Interval = 0
  set Probe points = 1, 0.5
end
subsection Sweep
  set Axes = Nonlinear solver/Tolerance = 1e-6, 1e-9
  set Directory = tables
end
"""


def main():
    args = sc.parse(sc.parser(__doc__))
    c, work = sc.begin("scene_relative_paths", args)
    scenes = os.path.join(work, "scenes")
    elsewhere = os.path.join(work, "elsewhere")
    for d in (scenes, os.path.join(work, "meshes"), elsewhere):
        os.makedirs(d)
    sc.write_text(os.path.join(work, "meshes", "square.msh"), MESH)
    scene = sc.write_text(os.path.join(scenes, "plate.prm"), SCENE)
    # The scene named by a relative path, from another folder.
    relative_scene = os.path.join("..", "scenes", "plate.prm")

    r = sc.run([args.vbe, "run", relative_scene], cwd=elsewhere)
    sc.require_success(c, r, "vbe run from another folder")
    out = os.path.join(scenes, "out")
    c.check(os.path.isfile(os.path.join(out, "probes.csv")),
            "no %s/probes.csv: Output/Directory = out is not relative to "
            "the scene's folder" % out)
    c.check(os.listdir(elsewhere) == [], "vbe wrote into the folder it ran "
            "in: %r" % os.listdir(elsewhere))
    c.check(r.stdout.strip() == "vbe: output in %s/ (open solution.pvd in "
            "ParaView)" % out, "the output line: %r" % r.stdout)

    r = sc.run([args.vbe, "run", relative_scene, "--set",
                "Output/Directory=out2"], cwd=elsewhere)
    sc.require_success(c, r, "vbe run --set Output/Directory=out2")
    c.check(os.path.isfile(os.path.join(scenes, "out2", "probes.csv")),
            "--set Output/Directory=out2 did not write into scenes/out2")

    r = sc.run([args.vbe, "sweep", relative_scene], cwd=elsewhere)
    sc.require_success(c, r, "vbe sweep from another folder")
    c.check(os.path.isfile(os.path.join(scenes, "tables", "sweep.csv")),
            "Sweep/Directory = tables did not write scenes/tables/sweep.csv")
    c.check(os.listdir(elsewhere) == [], "vbe sweep wrote into the folder "
            "it ran in: %r" % os.listdir(elsewhere))

    absolute = os.path.join(work, "absolute")
    r = sc.run([args.vbe, "run", scene, "--set", "Output/Directory=" +
                absolute], cwd=elsewhere)
    sc.require_success(c, r, "vbe run with an absolute Output/Directory")
    c.check(os.path.isfile(os.path.join(absolute, "probes.csv")),
            "an absolute Output/Directory was not used as it is")

    before = open(os.path.join(out, "probes.csv")).read()
    os.remove(os.path.join(out, "probes.csv"))
    r = sc.run([args.vbe, "run", os.path.join(out, "parameters.prm")],
               cwd=work)
    sc.require_success(c, r, "vbe run of the copy out/parameters.prm")
    again = os.path.join(out, "probes.csv")
    c.check(os.path.isfile(again) and open(again).read() == before,
            "the copy out/parameters.prm did not reproduce out/probes.csv")
    c.finish()


if __name__ == "__main__":
    main()
