#!/usr/bin/python3
"""bad_input_<case>: vbe rejects a bad scene cleanly, before any output.

Each case takes the text of parameters/default.prm, points Output/Directory
at a folder that does not exist yet, applies one error, writes the result
to bad.prm in the work folder and runs `vbe run bad.prm` (or `vbe validate`)
there. A rejected scene must

  * exit with code 2 (bad input): not 0, not 1 (simulation failed), not 3
    (internal error), not a signal (negative code, 134 abort, 139 segfault);
  * write exactly one non-empty line to stderr, "vbe: error: bad.prm: ...",
    that names the file, the entry and the reason;
  * not create the output folder (every check precedes any output).

With --mpiexec the same runs on 2 ranks: every rank must reach the same
verdict (no hang, one message from rank 0).

validate_good checks that `vbe validate` accepts the unmodified default
scene with exit 0 and writes nothing.

    check_bad_input.py --list   prints the case names (for CMake).
"""

import argparse
import os
import re
import sys

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import scene_common as sc  # noqa: E402


def setter(section, entry, value):
    return lambda text: sc.set_entry(text, section, entry, value)


def chain(*edits):
    def apply(text):
        for edit in edits:
            text = edit(text)
        return text
    return apply


HERE = os.path.dirname(os.path.abspath(__file__))
TETRAHEDRAL_MESH = os.path.join(HERE, "tetrahedral_box.msh")
PRISM_MESH = os.path.join(HERE, "prism_slab.msh")
# Geometries that gmsh meshes at run time (check_gmsh_geometry.py).
BAD_GEOMETRY = os.path.join(HERE, "gmsh_bad_syntax.geo")
BLOCK_GEOMETRY = os.path.join(HERE, "gmsh_block.geo")
PLATE_GEOMETRY = os.path.join(HERE, "gmsh_plate.geo")
TETRAHEDRA = chain(setter("Mesh", "Source", "file"),
                   setter("Mesh", "File", TETRAHEDRAL_MESH),
                   setter("Boundary conditions", "Clamped boundary ids", "1"))

# Half of the default bar, for Mesh/Bodies.
BAR_HALF = ("subdivided_hyper_rectangle(8, 2, 2 : 0, 0, 0 : 0.5, 0.1, 0.1 "
            ": true)")

# name: (command, edit of the scene text, --set arguments, words that the
# error line must contain: the entry and the reason).
CASES = {
    "unknown_entry": ("run", setter("Time", "Colour", "red"), [],
                      ["Colour", "declared"]),
    "unknown_entry_override": ("run", None, ["Time/Colour=red"],
                               ["Colour", "declared"]),
    # A misspelled name: the line, the subsection and the nearest name.
    "misspelled_entry": ("run", setter("Materials/Material 0",
                                       "Youngs modulus", "2e6"), [],
                         ["Youngs modulus", "Materials/Material 0/", "line ",
                          "did you mean 'Young's modulus'?"]),
    "misspelled_subsection": ("run",
                              lambda text: text.replace("subsection Time",
                                                        "subsection Tme"), [],
                              ["Tme", "line ", "did you mean 'Time'?"]),
    "fe_degree_out_of_range": ("run",
                               setter("Discretization",
                                      "Finite element degree", "9"), [],
                               ["Finite element degree", "9", "pattern"]),
    "solver_not_in_selection": ("run",
                                setter("Linear solver", "Solver", "foo"), [],
                                ["Solver", "foo", "pattern"]),
    "missing_mesh_file": ("run",
                          chain(setter("Mesh", "Source", "file"),
                                setter("Mesh", "File", "no_such_mesh.msh")),
                          [], ["Mesh/File", "no_such_mesh.msh",
                               "does not exist"]),
    # A geometry File (issue 27): gmsh's own message, on every rank; a
    # file of no known kind; meshing entries with a .msh; cells other than
    # hexahedra where Mesh recombine asks for them; a 2D geometry in 3D.
    "gmsh_syntax_error": ("run",
                          chain(setter("Mesh", "Source", "file"),
                                setter("Mesh", "File", BAD_GEOMETRY)),
                          [], ["Mesh/File", "gmsh cannot mesh",
                               "gmsh_bad_syntax.geo:6: syntax error"]),
    "missing_geometry_file": ("run",
                              chain(setter("Mesh", "Source", "file"),
                                    setter("Mesh", "File", "no_such.geo")),
                              [], ["Mesh/File", "no_such.geo",
                                   "does not exist"]),
    "mesh_file_extension": ("run",
                            chain(setter("Mesh", "Source", "file"),
                                  setter("Mesh", "File",
                                         os.path.join(HERE, "time_order.prm"))),
                            [], ["Mesh/File", "time_order.prm",
                                 "neither a gmsh mesh (.msh) nor a geometry"]),
    "gmsh_entry_with_msh": ("run",
                            chain(TETRAHEDRA,
                                  setter("Mesh", "Mesh size", "0.1")),
                            [], ["Mesh/Mesh size", "tetrahedral_box.msh",
                                 "is a mesh"]),
    "gmsh_recombine_not_hexahedra": ("validate",
                                     chain(setter("Mesh", "Source", "file"),
                                           setter("Mesh", "File",
                                                  BLOCK_GEOMETRY),
                                           setter("Mesh", "Mesh size", "0.2"),
                                           setter("Mesh", "Mesh recombine",
                                                  "recombine")),
                                     [], ["Mesh/File", "gmsh_block.geo",
                                          "not hexahedra",
                                          "Mesh recombine = subdivide"]),
    "gmsh_mesh_size_too_small": ("validate",
                                 chain(setter("Mesh", "Source", "file"),
                                       setter("Mesh", "File", BLOCK_GEOMETRY),
                                       setter("Mesh", "Mesh size", "1e-5")),
                                 [], ["Mesh/File", "Mesh size 1e-05",
                                      "more than 1e7"]),
    "gmsh_geometry_lower_dimension": ("validate",
                                      chain(setter("Mesh", "Source", "file"),
                                            setter("Mesh", "File",
                                                   PLATE_GEOMETRY)),
                                      [], ["Mesh/File", "gmsh_plate.geo",
                                           "no 3D elements"]),
    # Prisms (and pyramids, mixed meshes) would need an hp element
    # collection; deal.II 9.4 cannot even read gmsh prisms in 3D, and says
    # so. (A tetrahedral mesh crashed vbe validate before issue 10.)
    "prism_mesh": ("validate",
                   chain(setter("Mesh", "Source", "file"),
                         setter("Mesh", "File", PRISM_MESH)),
                   [], ["Mesh/File", "prism_slab.msh", "not supported"]),
    "simplex_lumped_p2": ("run",
                          chain(TETRAHEDRA,
                                setter("Discretization",
                                       "Finite element degree", "2"),
                                setter("Discretization", "Lumped mass",
                                       "true")),
                          [], ["Discretization/Lumped mass", "P2"]),
    "simplex_degree_3": ("run",
                         chain(TETRAHEDRA,
                               setter("Discretization",
                                      "Finite element degree", "3")),
                         [], ["Finite element degree", "degree 1 or 2"]),
    # An output folder that cannot be made: found before the first step.
    "output_directory_unwritable": ("run",
                                    setter("Output", "Directory",
                                           "bad.prm/out"),
                                    [], ["Output/Directory",
                                         "Not a directory"]),
    # The memory estimate replaces the old fixed cap of 10 refinements.
    "refinements_beyond_memory": ("validate",
                                  setter("Mesh", "Global refinements", "12"),
                                  [], ["Mesh/Global refinements", "GiB",
                                       "Memory limit"]),
    "traction_unknown_boundary_id": ("run", None,
                                     ["Loads/Traction/Boundary ids=9"],
                                     ["Loads/Traction/Boundary ids", "9",
                                      "does not exist"]),
    "traction_wrong_components": ("run", None,
                                  ["Loads/Traction/Boundary ids=1",
                                   "Loads/Traction/Traction=0; 1e3"],
                                  ["Loads/Traction/Traction",
                                   "3 expressions"]),
    "pressure_wrong_components": ("run", None,
                                  ["Loads/Pressure/Boundary ids=1",
                                   "Loads/Pressure/Pressure=1e3; 0"],
                                  ["Loads/Pressure/Pressure", "1 expression"]),
    "body_force_bad_expression": ("run", None,
                                  ["Loads/Body force=0; 0; 5*q"],
                                  ["Loads/Body force", "expressions"]),
    "unknown_boundary_id": ("run",
                            setter("Boundary conditions",
                                   "Clamped boundary ids", "17"), [],
                            ["Clamped boundary ids", "17", "does not exist"]),
    "time_step_zero": ("run", setter("Time", "Time step", "0"), [],
                       ["Time/Time step", "positive"]),
    "time_step_negative": ("run", setter("Time", "Time step", "-0.01"), [],
                           ["Time/Time step", "positive"]),
    "poisson_ratio_half": ("run",
                           setter("Materials/Material 0", "Poisson's ratio",
                                  "0.5"), [],
                           ["Poisson's ratio", "(-1, 0.5)"]),
    "probe_outside_mesh": ("run",
                           setter("Output", "Probe points",
                                  "1, 0.05, 0.05; 2, 0.05, 0.05"), [],
                           ["Output/Probe points", "outside the mesh"]),
    "gravity_wrong_length": ("run", setter("Loads", "Gravity", "0, -9.81"),
                             [], ["Loads/Gravity", "3 components"]),
    "material_region_malformed": ("run",
                                  setter("Mesh", "Material regions",
                                         "1 : 0, 0 : 1, 1"), [],
                                  ["Mesh/Material regions", "is not"]),
    # Mesh/Bodies: a shift of the wrong length (found while parsing), two
    # bodies that share a face (found when the mesh is made), bodies with
    # a gmsh file.
    "mesh_bodies_bad_shift": ("run",
                              setter("Mesh", "Bodies", BAR_HALF + "; " +
                                     BAR_HALF + " shift(0.6, 0)"), [],
                              ["Mesh/Bodies", "body 2", "shift(0.6, 0)",
                               "not 3 numbers"]),
    "mesh_bodies_touching": ("validate",
                             setter("Mesh", "Bodies", BAR_HALF + "; " +
                                    BAR_HALF + " shift(0.5, 0, 0)"), [],
                             ["Mesh/Bodies", "bodies 1", "and 2", "touch"]),
    "mesh_bodies_with_file": ("run",
                              chain(setter("Mesh", "Source", "file"),
                                    setter("Mesh", "File", TETRAHEDRAL_MESH),
                                    setter("Mesh", "Bodies", BAR_HALF)), [],
                              ["Mesh/Bodies", "Source = file"]),
    "material_id_not_listed": ("run",
                               setter("Mesh", "Material regions",
                                      "3 : 0, 0, 0 : 0.5, 1, 1"), [],
                               ["Material ids", "material id 3"]),
    "bad_expression": ("run", None,
                       ["Initial conditions/Initial velocity=0; 0; 2*w"],
                       ["Initial conditions/Initial velocity", "expressions",
                        "component 3 of 3 ('2*w')", "x,y,z"]),
    "override_without_value": ("run", None, ["Time/Time step"],
                               ["--set Time/Time step", "Subsection/Entry=value"]),
    "validate_bad": ("validate", setter("Time", "Time step", "0"), [],
                     ["Time/Time step", "positive"]),
    "validate_good": ("validate", None, [], None),
    # Contact (issue 13): the default bar spans z in [0, 0.1].
    "contact_unknown_obstacle": ("run", None, ["Contact/Obstacles=cube: 0, 0, 1 | 0"],
                                 ["Contact/Obstacles", "unknown obstacle"]),
    "contact_zero_normal": ("run", None, ["Contact/Obstacles=plane: 0, 0, 0 | -1"],
                            ["Contact/Obstacles", "normal", "zero"]),
    "contact_wrong_components": ("run", None, ["Contact/Obstacles=plane: 0, 1 | -1"],
                                 ["Contact/Obstacles", "3 components"]),
    "contact_bad_radius": ("run", None,
                           ["Contact/Obstacles=sphere: 0, 0, 2 | -0.1"],
                           ["Contact/Obstacles", "positive number"]),
    "contact_bad_expression": ("run", None, ["Contact/Obstacles=plane: 0, 0, 1 | -1 + q"],
                               ["Contact/Obstacles", "expression"]),
    "contact_unknown_boundary_id": ("run", None,
                                    ["Contact/Obstacles=plane: 0, 0, 1 | -1",
                                     "Contact/Boundary ids=9"],
                                    ["Contact/Boundary ids", "9", "does not exist"]),
    "contact_starts_inside": ("run", None, ["Contact/Obstacles=plane: 0, 0, 1 | 0.05"],
                              ["Contact/Obstacles", "starts inside"]),
    # ROL (issue 14): an entry outside its selection, in the file and as
    # an override; a Newton-only entry with the ROL backend.
    "rol_step_not_in_selection": ("run",
                                  lambda text: text.replace(
                                      "subsection Nonlinear solver\n",
                                      "subsection Nonlinear solver\n"
                                      "  subsection ROL\n"
                                      "    set Step = trust\n"
                                      "  end\n", 1), [],
                                  ["Step", "trust", "pattern"]),
    "rol_tolerance_override": ("run", None,
                               ["Nonlinear solver/ROL/Krylov relative tolerance=2"],
                               ["Nonlinear solver/ROL/Krylov relative tolerance",
                                "pattern"]),
    "rol_iteration_budget": ("run", None,
                             ["Nonlinear solver/Backend=rol",
                              "Nonlinear solver/Iteration budget=3"],
                             ["Nonlinear solver/Iteration budget",
                              "Newton option", "rol"]),
}


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--list", action="store_true")
    parser.add_argument("--vbe")
    parser.add_argument("--scene", help="parameters/default.prm")
    parser.add_argument("--work-dir")
    parser.add_argument("--case", choices=sorted(CASES))
    parser.add_argument("--mpiexec",
                        help="run vbe under '<mpiexec> -np 2 --oversubscribe'")
    args = sc.parse(parser)
    if args.list:
        print(";".join(sorted(CASES)))
        return
    if not (args.vbe and args.scene and args.work_dir and args.case):
        parser.error("--vbe, --scene, --work-dir and --case are required")

    c, work = sc.begin("bad_input_" + args.case, args)
    command, edit, overrides, words = CASES[args.case]
    out = os.path.join(work, "out")
    with open(args.scene) as f:
        text = f.read()
    text = sc.set_entry(text, "Output", "Directory", out)
    if edit is not None:
        edited = edit(text)
        if edited == text:
            c.fatal("the edit of case %s did not change the scene" % args.case)
        text = edited
    name = "bad.prm" if words else "good.prm"
    sc.write_text(os.path.join(work, name), text)
    cmd = sc.on_ranks(sc.vbe_command(args.vbe, command, name, overrides),
                      2 if args.mpiexec else 1, args.mpiexec)
    result = sc.run(cmd, cwd=work, timeout=120)
    print("exit code %d\n--- stdout:\n%s--- stderr:\n%s"
          % (result.returncode, result.stdout, result.stderr), flush=True)

    if words is None:
        c.check(result.returncode == 0,
                "vbe %s %s exited %d, expected 0" % (command, name,
                                                     result.returncode))
        c.check(result.stderr.strip() == "",
                "vbe %s wrote to stderr: %r" % (command, result.stderr))
    else:
        code = result.returncode
        crash = ("killed by signal %d" % -code if code < 0 else
                 "abort" if code == 134 else
                 "segmentation fault" if code == 139 else
                 "internal error" if code == 3 else None)
        c.check(code == 2,
                "vbe %s %s exited %d%s, expected 2 (bad input)"
                % (command, name, code, " (%s)" % crash if crash else ""))
        lines = result.stderr.splitlines()
        if args.mpiexec:
            lines = sc.before_banner(lines)
        c.check(len(lines) == 1 and lines[0].strip() != "",
                "stderr must be exactly one non-empty line, got %d lines: %r"
                % (len(lines), result.stderr))
        line = lines[0] if lines else ""
        c.check(line.startswith("vbe: error: " + name + ": "),
                "the error line does not start with 'vbe: error: %s: ': %r"
                % (name, line))
        for w in words:
            c.check(w in line, "the error line does not contain %r: %r"
                    % (w, line))
        # A message that cites a line of the file must cite the right one.
        cited = re.search(r"[Ll]ine <?(\d+)>?", line)
        if cited:
            number = int(cited.group(1))
            lines_of_file = text.split("\n")
            quoted = (lines_of_file[number - 1]
                      if 1 <= number <= len(lines_of_file) else "")
            c.check(words[0] in quoted,
                    "the error cites line %d of %s, %r, which does not hold "
                    "the bad entry %r" % (number, name, quoted, words[0]))
    c.check(not os.path.exists(out),
            "the output folder %s was created although %s" %
            (out, "the scene is bad" if words else "validate writes nothing"))
    c.finish()


if __name__ == "__main__":
    main()
