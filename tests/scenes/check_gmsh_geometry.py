#!/usr/bin/python3
"""scene_gmsh_*: a geometry Mesh/File (.geo) meshed by vbe at run time is
the mesh gmsh's command line makes with the same options.

--part cli (scene_gmsh_same_as_cli): for each case below, `gmsh -2|-3
-format msh22 <options> file.geo -o case.msh` (the gmsh command line) and
vbe on the .geo with the matching Mesh entries. Both scenes run one
quasi-static step (clamped on boundary id 1, pulled by a traction on
boundary id 2) and write the VTU of steps 0 and 1. Checks, .geo scene
against .msh scene: the same number of cells, of the expected kind
(quadrilaterals/hexahedra where recombined or subdivided, else simplices),
as many as the .msh holds of the scene's dimension; the same vertex
coordinates cell by cell to 1e-12 (the VTU points); the same material id
of every cell; the same set of boundary ids (the one-line error of a
clamped id the mesh lacks lists them), which is the set of physical tags
of the .msh's faces; the same displacement after the step to 1e-12
relative (the traction and the clamp act on the faces of ids 1 and 2, so
the faces carry the same ids). Cases: a ring of quadrilaterals (Blossom
recombination), a plate with a hole of triangles (Delaunay), a block with
a hole of hexahedra (tetrahedra subdivided) and of tetrahedra (MMG3D),
Cook's membrane with its constant N set from the scene (-setnumber).

--part cooks (scene_gmsh_cooks_membrane): parameters/cooks_membrane.prm
(meshes/cooks_membrane.geo, meshed at run time) gives the probes of the
same scene on meshes/cooks_membrane_16.msh byte for byte, and the same
statistics in every column but wall time: the shipped answer is kept.

--part mpi (mpi_gmsh_two_ranks): parameters/contact_ring_drop.prm (a .geo
meshed at run time on rank 0 only, contact with the floor) to t = 0.15 s
on 2 ranks gives the 1-rank probes to 1e-8 relative to the largest probe
displacement and the same Newton iteration counts (the tolerances of
mpi_default_two_ranks).

--part crash (scene_gmsh_crash): gmsh 4.8.4 segfaults when it recombines
the plate's triangles meshed with Frontal-Delaunay for quads; vbe (which
runs gmsh in a child process) reports it in one line naming Mesh/File,
exits 2 and writes no output folder. Skipped with another gmsh version.
"""

import os
import re
import subprocess
import sys

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import scene_common as sc  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
MESHES = os.path.join(ROOT, "meshes")

# name: (geometry, dimension, vbe Mesh entries, gmsh command line options,
# cell kind ("hypercube" or "simplex"), clamped id, pulled id).
CASES = {
    "ring_quadrilaterals": (
        os.path.join(MESHES, "contact_ring.geo"), 2,
        {"Mesh size": "0.01", "Mesh recombine": "recombine"},
        ["-clmax", "0.01", "-setnumber", "Mesh.RecombineAll", "1"],
        "hypercube", 2, 1),
    "plate_triangles": (
        os.path.join(HERE, "gmsh_plate.geo"), 2,
        {"Mesh size": "0.1", "Mesh algorithm": "delaunay"},
        ["-clmax", "0.1", "-algo", "del2d"], "simplex", 1, 2),
    "block_hexahedra": (
        os.path.join(HERE, "gmsh_block.geo"), 3,
        {"Mesh size": "0.15", "Mesh recombine": "subdivide"},
        ["-clmax", "0.15", "-setnumber", "Mesh.SubdivisionAlgorithm", "2"],
        "hypercube", 1, 2),
    "block_tetrahedra": (
        os.path.join(HERE, "gmsh_block.geo"), 3,
        {"Mesh size": "0.1", "Mesh volume algorithm": "mmg3d"},
        ["-clmax", "0.1", "-algo", "mmg3d"], "simplex", 1, 2),
    "cooks_membrane_n8": (
        os.path.join(MESHES, "cooks_membrane.geo"), 2,
        {"Geometry numbers": "N = 8"}, ["-setnumber", "N", "8"],
        "hypercube", 1, 2),
}

# VTK cell types: quadrilateral, hexahedron; triangle, tetrahedron.
CELL_TYPES = {("hypercube", 2): 9, ("hypercube", 3): 12,
              ("simplex", 2): 5, ("simplex", 3): 10}


def scene_text(dimension, mesh_file, entries, clamped, pulled):
    """A one-step quasi-static scene on mesh_file."""
    zero = "; ".join(["0"] * dimension)
    pull = "; ".join(["1e4*t"] + ["0"] * (dimension - 1))
    lines = ["set Dimension = %d" % dimension, "subsection Mesh",
             "  set Source = file", "  set File = " + mesh_file]
    lines += ["  set %s = %s" % (k, v) for k, v in entries.items()]
    lines += ["end",
              "subsection Materials", "  set Material ids = 1",
              "  subsection Material 1", "    set Model = neo_hookean",
              "    set Young's modulus = 1e6", "    set Poisson's ratio = 0.3",
              "    set Density = 1", "  end", "end",
              "subsection Boundary conditions",
              "  set Clamped boundary ids = %d" % clamped, "end",
              "subsection Loads", "  set Gravity = " + zero.replace(";", ","),
              "  subsection Traction", "    set Boundary ids = %d" % pulled,
              "    set Traction = " + pull, "  end", "end",
              "subsection Time", "  set Quasi-static = true",
              "  set Time step = 1", "  set End time = 1", "end",
              "subsection Output", "  set Interval = 1", "end", ""]
    return "\n".join(lines)


def read_vtu(path):
    """(points, cells as point-index tuples, cell types, point arrays,
    cell arrays) of a VTU file."""
    import vtk
    from vtk.util.numpy_support import vtk_to_numpy
    reader = vtk.vtkXMLUnstructuredGridReader()
    reader.SetFileName(path)
    reader.Update()
    grid = reader.GetOutput()
    points = vtk_to_numpy(grid.GetPoints().GetData())
    cells, types = [], []
    for c in range(grid.GetNumberOfCells()):
        cell = grid.GetCell(c)
        types.append(cell.GetCellType())
        cells.append(tuple(cell.GetPointId(i)
                           for i in range(cell.GetNumberOfPoints())))
    point_data = {grid.GetPointData().GetArrayName(i):
                  vtk_to_numpy(grid.GetPointData().GetArray(i))
                  for i in range(grid.GetPointData().GetNumberOfArrays())}
    cell_data = {grid.GetCellData().GetArrayName(i):
                 vtk_to_numpy(grid.GetCellData().GetArray(i))
                 for i in range(grid.GetCellData().GetNumberOfArrays())}
    return points, cells, types, point_data, cell_data


def msh_counts(path, dimension):
    """(elements of the dimension, physical tags of the faces) of a .msh
    2.2 file."""
    element_dimension = {1: 1, 2: 2, 3: 2, 4: 3, 5: 3, 15: 0}
    cells, face_tags = 0, set()
    with open(path) as f:
        lines = f.read().split("$Elements\n", 1)[1].split("\n")
    for line in lines[1:int(lines[0]) + 1]:
        fields = line.split()
        d = element_dimension.get(int(fields[1]), -1)
        if d == dimension:
            cells += 1
        elif d == dimension - 1:
            face_tags.add(int(fields[3]))
    return cells, face_tags


def boundary_ids(c, vbe, scene, work):
    """The mesh's boundary ids, from the error of a clamped id it lacks."""
    result = sc.run(sc.vbe_command(vbe, "validate", scene, [
        "Boundary conditions/Clamped boundary ids=250"]), work)
    found = re.search(r"boundary id 250 does not exist in the mesh "
                      r"\(it has ([0-9, ]*)\)", result.stderr)
    if not c.check(found is not None,
                   "no list of boundary ids in %r" % result.stderr):
        return None
    return {int(x) for x in found.group(1).split(",") if x.strip()}


def check_case(c, args, name, work):
    geometry, dim, entries, options, kind, clamped, pulled = CASES[name]
    msh = os.path.join(work, name + ".msh")
    cli = ["gmsh", "-%d" % dim, "-format", "msh22"] + options + \
          [geometry, "-o", msh]
    sc.require_success(c, sc.run(cli, work), " ".join(cli))
    outputs, ids = {}, {}
    for label, mesh_file, mesh_entries in (("geo", geometry, entries),
                                           ("msh", msh, {})):
        scene = sc.write_text(os.path.join(work, "%s_%s.prm" % (name, label)),
                              scene_text(dim, mesh_file, mesh_entries,
                                         clamped, pulled))
        outputs[label], _ = sc.run_scene(c, args.vbe, scene, work,
                                         name + "_" + label + "_out")
        ids[label] = boundary_ids(c, args.vbe, scene, work)
    step0 = {k: read_vtu(os.path.join(v, "solution-00000.vtu"))
             for k, v in outputs.items()}
    step1 = {k: read_vtu(os.path.join(v, "solution-00001.vtu"))
             for k, v in outputs.items()}
    # DataOut writes cell values (material_id) at the cell's own points.
    (gp, gc, gt, gcd, _), (mp, mc, mt, mcd, _) = step0["geo"], step0["msh"]
    cells, face_tags = msh_counts(msh, dim)
    c.check(len(gc) == len(mc) == cells,
            "%s: %d cells from the .geo, %d from the .msh, which holds %d"
            % (name, len(gc), len(mc), cells))
    c.check(set(gt) == {CELL_TYPES[(kind, dim)]},
            "%s: VTK cell types %s, expected only %d (%s)"
            % (name, sorted(set(gt)), CELL_TYPES[(kind, dim)], kind))
    c.check(gc == mc and gt == mt, "%s: the cells differ" % name)
    if c.check(gp.shape == mp.shape, "%s: %s points against %s"
               % (name, gp.shape, mp.shape)):
        gap = abs(gp - mp).max()
        c.check(gap <= 1e-12, "%s: vertices differ by %g" % (name, gap))
    c.check(gcd["material_id"].shape == mcd["material_id"].shape and
            (gcd["material_id"] == mcd["material_id"]).all() and
            set(gcd["material_id"]) == {1},
            "%s: material ids differ or are not all 1" % name)
    c.check(ids["geo"] is not None and ids["geo"] == ids["msh"] == face_tags,
            "%s: boundary ids %s (.geo), %s (.msh), face tags of the .msh %s"
            % (name, ids["geo"], ids["msh"], face_tags))
    ug, um = step1["geo"][3]["displacement"], step1["msh"][3]["displacement"]
    scale = max(abs(um).max(), 1e-300)
    c.check(ug.shape == um.shape and abs(ug - um).max() <= 1e-12 * scale,
            "%s: the displacements after the step differ (largest %g)"
            % (name, scale))
    c.check(abs(um).max() > 0, "%s: nothing moved" % name)


def part_cooks(c, args, work):
    scene = os.path.join(ROOT, "parameters", "cooks_membrane.prm")
    geo, _ = sc.run_scene(c, args.vbe, scene, work, "geo",
                          ["Output/Interval=0"])
    msh, _ = sc.run_scene(c, args.vbe, scene, work, "msh", [
        "Output/Interval=0",
        "Mesh/File=" + os.path.join(MESHES, "cooks_membrane_16.msh")])
    probes = [open(os.path.join(d, "probes.csv")).read() for d in (geo, msh)]
    c.check(probes[0] == probes[1] and probes[0].count("\n") > 2,
            "the probes of the .geo and the .msh scenes differ")
    rows = [sc.vt.read_rows(os.path.join(d, "statistics.csv"))
            for d in (geo, msh)]
    c.check(len(rows[0]) == len(rows[1]) == 11,
            "not the initial state and 10 load steps each")
    for a, b in zip(*rows):
        differ = sorted(k for k in a if "seconds" not in k and a[k] != b[k])
        c.check(not differ, "step %s: columns %s differ" % (a["step"], differ))


def part_mpi(c, args, work):
    scene = os.path.join(ROOT, "parameters", "contact_ring_drop.prm")
    sets = ["Time/End time=0.15", "Output/Interval=0"]
    one, _ = sc.run_scene(c, args.vbe, scene, work, "one", sets)
    two, _ = sc.run_scene(c, args.vbe, scene, work, "two", sets, ranks=2,
                          mpiexec=args.mpiexec)
    p1, p2 = (sc.read_csv(os.path.join(d, "probes.csv")) for d in (one, two))
    columns = [k for k in p1[0] if k.startswith("u")]
    scale = max(abs(float(r[k])) for r in p1 for k in columns)
    c.check(len(p1) == len(p2) and scale > 0.01,
            "probe rows %d and %d, largest displacement %g"
            % (len(p1), len(p2), scale))
    for a, b in zip(p1, p2):
        for k in columns:
            c.check(abs(float(a[k]) - float(b[k])) <= 1e-8 * scale,
                    "step %s %s: %s on 1 rank, %s on 2" % (a["step"], k,
                                                           a[k], b[k]))
    s1, s2 = (sc.read_csv(os.path.join(d, "statistics.csv")) for d in (one, two))
    c.check([r["newton_iterations"] for r in s1] ==
            [r["newton_iterations"] for r in s2],
            "Newton iteration counts differ between 1 and 2 ranks")
    c.check(any(float(r["contact_force"]) > 0 for r in s1),
            "the ring never touched the floor by t = 0.15 s")


def part_crash(c, args, work):
    version = subprocess.run(["gmsh", "--version"], capture_output=True,
                             text=True)
    if (version.stdout + version.stderr).strip() != "4.8.4":
        print("gmsh is not 4.8.4: its crash on this input is not known; "
              "skipped")
        return
    out = os.path.join(work, "out")
    text = scene_text(2, os.path.join(HERE, "gmsh_plate.geo"), {
        "Mesh size": "0.1", "Mesh recombine": "recombine",
        "Mesh algorithm": "frontal_delaunay_quads"}, 1, 2)
    scene = sc.write_text(os.path.join(work, "crash.prm"),
                          sc.set_entry(text, "Output", "Directory", out))
    result = sc.run(sc.vbe_command(args.vbe, "run", scene, []), work)
    lines = result.stderr.splitlines()
    c.check(result.returncode == 2, "exit %d, expected 2" % result.returncode)
    c.check(len(lines) == 1 and "Mesh/File" in lines[0] and
            "gmsh crashed (signal 11" in lines[0],
            "expected one line naming Mesh/File and gmsh's crash: %r"
            % result.stderr)
    c.check(result.stdout.strip() == "", "stdout: %r" % result.stdout)
    c.check(not os.path.exists(out), "the output folder was created")


def main():
    parser = sc.parser(__doc__)
    parser.add_argument("--part", required=True,
                        choices=["cli", "cooks", "mpi", "crash"])
    parser.add_argument("--mpiexec")
    args = sc.parse(parser)
    c, work = sc.begin("scene_gmsh_" + args.part, args)
    if args.part == "cli":
        if not sc.has_module("vtk"):
            c.fatal("the vtk Python module is missing")
        for name in CASES:
            check_case(c, args, name, work)
    elif args.part == "cooks":
        part_cooks(c, args, work)
    elif args.part == "mpi":
        part_mpi(c, args, work)
    else:
        part_crash(c, args, work)
    c.finish()


if __name__ == "__main__":
    main()
