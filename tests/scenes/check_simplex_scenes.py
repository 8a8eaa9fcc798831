#!/usr/bin/python3
"""scene_simplex_*: tetrahedral meshes run, agree with hexahedra, and give
the same answer on 1 and 2 ranks.

--part gmsh (scene_simplex_gmsh): the tetrahedral gmsh box that made
`vbe validate` and `vbe run` die with SIGSEGV before issue 10
(tests/scenes/tetrahedral_box.msh, 1 x 0.2 x 0.2, clamped at x = 0 by its
physical surface 1) swings under gravity for 5 steps with P1 and with P2.
Checks: every step converges; min J > 0; the tip moves down; the VTU
series is whole; with one global refinement the mesh has 8x the cells and
still runs; the same mesh in gmsh's format 4.1 gives the format-2.2 probes
to 1e-12 relative.

--part mpi (mpi_simplex_two_ranks; --ranks 3: mpi_simplex_three_ranks,
oversubscribed): the same P2 scene on 2 (3) ranks (a fully
distributed mesh partitioned by METIS) gives the 1-rank statistics and
probes: energies relative 1e-8, probes 1e-8 relative to the largest probe
displacement (the tolerances of mpi_default_two_ranks, whose docstring
derives them), iteration counts exactly; the .pvtu pieces exist.

--part cantilever (scene_simplex_cantilever): a quasi-static Neo-Hookean
cantilever (1 x 0.1 x 0.1, E = 2e7, under its weight as a body force, tip deflection ~7% of
the length) on the 10 x 1 x 1 box, hexahedral Q2 against the same box split
into 24 tetrahedra per hexahedron (deal.II's convert_hypercube_to_simplex_
mesh) with P2 and P1. The tip deflections differ by the discretization
error only. Measured: Q2 -0.07264, P2 -0.07279 (0.2% apart), P1 -0.04572
(37% stiffer: linear tetrahedra lock in bending), P1 refined once
-0.05908 (19%). The test asserts P2 within 1.5% of Q2, P1 stiffer than Q2
but within 45%, and one refinement closing at least a third of P1's gap.
"""

import os
import sys

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import scene_common as sc  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
TET_BOX = os.path.join(HERE, "tetrahedral_box.msh")
TET_BOX_V41 = os.path.join(HERE, "tetrahedral_box_v41.msh")  # gmsh 4.1

GMSH_SCENE = """# The tetrahedral box of check_simplex_scenes.py
subsection Mesh
  set Source = file
  set File = %s
end
subsection Discretization
  set Finite element degree = %d
end
subsection Materials
  subsection Material 0
    set Model = neo_hookean
    set Young's modulus = 2e6
    set Poisson's ratio = 0.3
    set Density = 1000
  end
end
subsection Boundary conditions
  set Clamped boundary ids = 1
end
subsection Loads
  set Gravity = 0, 0, -9.81
end
subsection Time
  set Time step = 0.01
  set End time = 0.05
end
subsection Output
  set Quiet = true
  set Interval = 5
  set Probe points = 1, 0.1, 0.1; 0.5, 0.1, 0.1
end
"""

CANTILEVER_SCENE = """# Quasi-static cantilever of check_simplex_scenes.py
subsection Mesh
  set Generator arguments = 10, 1, 1 : 0, 0, 0 : 1, 0.1, 0.1 : true
  set Cell type = %s
  set Global refinements = %d
end
subsection Discretization
  set Finite element degree = %d
end
subsection Materials
  subsection Material 0
    set Model = neo_hookean
    set Young's modulus = 2e7
    set Poisson's ratio = 0.3
    set Density = 1000
  end
end
subsection Boundary conditions
  set Clamped boundary ids = 0
end
subsection Time
  set Quasi-static = true
  set Time step = 0.5
  set End time = 1
end
subsection Loads
  # rho g, ramped over the two load steps
  set Gravity = 0, 0, 0
  set Body force = 0; 0; -9810*t
end
subsection Output
  set Quiet = true
  set Interval = 0
  set Probe points = 1, 0.05, 0.05
end
"""

CLOSE = ("time", "dt", "elastic_energy", "kinetic_energy",
         "gravitational_energy", "load_energy", "total_energy",
         "potential_start", "potential_predictor", "potential_final", "min_J", "momentum_x",
         "momentum_y", "momentum_z")
IGNORED = ("gradient_norm", "max_step_over_dt", "wall_seconds")
TIMEOUT = 600  # seconds per run


def write(work, name, text):
    return sc.write_text(os.path.join(work, name), text)


def check_converged(c, label, stats, steps):
    c.check(len(stats) == steps + 1, "%s: %d rows, expected %d"
            % (label, len(stats), steps + 1))
    for r in stats[1:]:
        c.check(r["converged"] == 1, "%s: step %d did not converge"
                % (label, r["step"]))
        c.check(r["min_J"] > 0, "%s: step %d min J = %g"
                % (label, r["step"], r["min_J"]))


def part_gmsh(c, vbe, work):
    for degree in (1, 2):
        scene = write(work, "box_p%d.prm" % degree, GMSH_SCENE % (TET_BOX, degree))
        out, _ = sc.run_scene(c, vbe, scene, work, "p%d" % degree,
                              timeout=TIMEOUT)
        stats = sc.statistics(out)
        check_converged(c, "P%d" % degree, stats, 5)
        tip = sc.probe_rows(sc.probes(out), 0)
        c.check(all(b["uz"] < a["uz"] for a, b in zip(tip, tip[1:])),
                "P%d: the tip does not move down every step: %r"
                % (degree, [r["uz"] for r in tip]))
        sc.check_pvd(c, out, [0, 5])
        if degree == 1:
            probes_v22 = sc.probes(out)
    scene = write(work, "box_v41.prm", GMSH_SCENE % (TET_BOX_V41, 1))
    out, _ = sc.run_scene(c, vbe, scene, work, "p1_v41", timeout=TIMEOUT)
    probes_v41 = sc.probes(out)
    c.check(len(probes_v41) == len(probes_v22), "format 4.1: probe rows differ")
    for a, b in zip(probes_v22, probes_v41):
        for k in ("ux", "uy", "uz"):
            c.check(sc.close(a[k], b[k], 1e-12, 1e-18),
                    "format 4.1 step %d probe %d %s: %r, format 2.2: %r"
                    % (a["step"], a["probe"], k, b[k], a[k]))
    # One refinement: 8 tetrahedra per tetrahedron.
    scene = os.path.join(work, "box_p1.prm")
    _, coarse = sc.run_scene(c, vbe, scene, work, "p1_log",
                             ["Output/Quiet=false", "Time/End time=0.01"],
                             timeout=TIMEOUT)
    out, fine = sc.run_scene(c, vbe, scene, work, "p1_refined",
                             ["Mesh/Global refinements=1", "Output/Quiet=false",
                              "Time/End time=0.01"], timeout=TIMEOUT)

    def cells(log):
        for word in log.split(","):
            if word.strip().endswith(" cells"):
                return int(word.split()[0])
        return -1
    c.check(cells(fine.stdout) == 8 * cells(coarse.stdout),
            "one refinement: %d cells, expected 8 x %d"
            % (cells(fine.stdout), cells(coarse.stdout)))
    check_converged(c, "P1 refined", sc.statistics(out), 1)


def part_mpi(c, vbe, work, mpiexec, ranks):
    scene = write(work, "box_p2.prm", GMSH_SCENE % (TET_BOX, 2))
    serial, _ = sc.run_scene(c, vbe, scene, work, "np1", timeout=TIMEOUT)
    parallel, _ = sc.run_scene(c, vbe, scene, work, "np%d" % ranks,
                               ranks=ranks, mpiexec=mpiexec, timeout=TIMEOUT)
    s1 = sc.statistics(serial)
    s2 = sc.statistics(parallel)
    c.check(len(s1) == len(s2) == 6, "rows: %d on 1 rank, %d on 2" % (len(s1), len(s2)))
    for a, b in zip(s1, s2):
        for key in a:
            if key in IGNORED:
                continue
            if key in CLOSE:
                c.check(sc.close(a[key], b[key], 1e-8, 1e-12),
                        "step %d %s: %r (np 1) vs %r (np 2)"
                        % (a["step"], key, a[key], b[key]))
            else:
                c.check(a[key] == b[key], "step %d %s: %r (np 1) vs %r (np 2)"
                        % (a["step"], key, a[key], b[key]))
    p1 = sc.probes(serial)
    p2 = sc.probes(parallel)
    largest = max(abs(r[k]) for r in p1 for k in ("ux", "uy", "uz"))
    c.check(len(p1) == len(p2), "probe rows differ")
    for a, b in zip(p1, p2):
        for k in ("ux", "uy", "uz"):
            c.check(abs(a[k] - b[k]) <= 1e-9 + 1e-8 * largest,
                    "step %d probe %d %s: %r (np 1) vs %r (np 2)"
                    % (a["step"], a["probe"], k, a[k], b[k]))
    sc.check_pvd(c, parallel, [0, 5], rank_pieces=ranks)


def part_cantilever(c, vbe, work):
    tips = {}
    for label, cell_type, refinements, degree in (
            ("Q2", "hypercube", 0, 2), ("P2", "simplex", 0, 2),
            ("P1", "simplex", 0, 1), ("P1 refined", "simplex", 1, 1)):
        scene = write(work, label.replace(" ", "_") + ".prm",
                      CANTILEVER_SCENE % (cell_type, refinements, degree))
        out, _ = sc.run_scene(c, vbe, scene, work, label.replace(" ", "_"),
                              timeout=TIMEOUT)
        check_converged(c, label, sc.statistics(out), 2)
        tips[label] = sc.probes(out)[-1]["uz"]
        print("%-10s tip u_z = %.6g" % (label, tips[label]), flush=True)
    q2 = tips["Q2"]
    c.check(q2 < -0.03, "Q2 tip deflection %g: expected ~ -0.07" % q2)
    c.check(sc.close(tips["P2"], q2, 0.015, 0),
            "P2 tip %g vs Q2 %g: more than 1.5%% apart" % (tips["P2"], q2))
    c.check(abs(tips["P1"]) < abs(q2) and sc.close(tips["P1"], q2, 0.45, 0),
            "P1 tip %g vs Q2 %g: expected stiffer, within 45%%" % (tips["P1"], q2))
    c.check(abs(tips["P1 refined"] - q2) < (2 / 3) * abs(tips["P1"] - q2),
            "P1 refined %g does not close a third of P1's gap to Q2 %g (P1 %g)"
            % (tips["P1 refined"], q2, tips["P1"]))


def main():
    parser = sc.parser(__doc__)
    parser.add_argument("--part", choices=("gmsh", "mpi", "cantilever"),
                        required=True)
    parser.add_argument("--mpiexec")
    parser.add_argument("--ranks", type=int, default=2)
    args = sc.parse(parser)
    vbe = args.vbe
    c, work = sc.begin("simplex_" + args.part, args)
    if args.part == "gmsh":
        part_gmsh(c, vbe, work)
    elif args.part == "mpi":
        if not args.mpiexec:
            c.fatal("--part mpi needs --mpiexec")
        part_mpi(c, vbe, work, args.mpiexec, args.ranks)
    else:
        part_cantilever(c, vbe, work)
    c.finish()


if __name__ == "__main__":
    main()
