#!/usr/bin/env python3
"""Curved geometry converges at the mapping's order (issue 27).

1. The volume of the ball of parameters/contact_ball_drop.prm (hyper_ball,
   r = 0.1 m, with deal.II's default manifolds: the scene's `true`, a
   spherical manifold on the boundary cells, makes the volume of Q2 cells
   drift away under refinement, in deal.II itself; doc/meshes.md), as the
   cells integrate it (the `mesh:` line of vbe validate), at three
   refinements: with Q1 cells (straight sides, vertices
   on the sphere) the error falls as h^2; with Q2 elements and their
   isoparametric mapping as h^4 (step-10 of deal.II measures the same
   superconvergence of the area of a disc); with Q2 elements on straight
   cells (Discretization/Geometry = straight) it stays at h^2.
2. Lame's pressurized thick sphere (tests/scenes/lame_sphere.prm, linear
   elasticity, closed form): the L2 error of Q1 falls as h^2, of Q2 with
   curved geometry as h^3, and of Q2 on straight cells only as h^2, the
   geometry's error; on two ranks the curved Q2 error is the one rank's.
3. The output draws curved cells: Lagrange cells with the mapped points.
4. A gmsh mesh of order 2 (quad9, tests/scenes/quarter_disc.geo meshed
   at run time; hex27 and tet10 quarter cylinders) is read as curved cells: its area converges faster in the
   gmsh mesh size than order 1's h^2, and refinement keeps the geometry.
5. Bodies of Mesh/Bodies keep their curved geometry, moved with them: two
   balls (one rotated about a skew axis, both shifted) have at every
   refinement twice the volume of the one ball above, with Q2 curved cells,
   on 1 and 2 ranks; with flat() their volume is the coarse polyhedra's
   (inscribed cubes) at every refinement.
Rates are asserted within 0.3 of their theory (the coarsest meshes are
not yet asymptotic; the measured ones are printed).
"""

import math
import os
import re

import scene_common as sc

BALL = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(
    os.path.abspath(__file__)))), "parameters", "contact_ball_drop.prm")
BALL_VOLUME = 4.0 / 3.0 * math.pi * 0.1 ** 3
VOLUME = re.compile(r"mesh: .*, volume ([-+0-9.eE]+) m\^3")


def rates(errors):
    return [math.log(errors[k] / errors[k + 1], 2)
            for k in range(len(errors) - 1)]


def ball_volumes(checker, args, work, degree, geometry, refinements):
    errors = []
    for r in refinements:
        sets = ["Mesh/Generator arguments=0, 0, 0.15 : 0.1 : false",
                "Discretization/Finite element degree=%d" % degree,
                "Discretization/Geometry=" + geometry,
                "Mesh/Global refinements=%d" % r, "Output/Probe points="]
        result = sc.run(sc.vbe_command(args.vbe, "validate", BALL, sets),
                        work, timeout=300, echo=False)
        sc.require_success(checker, result, "vbe validate ball")
        errors.append(abs(float(VOLUME.search(result.stdout).group(1)) -
                          BALL_VOLUME) / BALL_VOLUME)
    print("ball Q%d %s: relative volume errors %s rates %s" % (
        degree, geometry, errors, rates(errors)), flush=True)
    return errors


TWO_BALLS = ("hyper_ball(0, 0, 0 : 0.1 : false) shift(-0.15, 0, 0.15)%s; "
             "hyper_ball(0, 0, 0 : 0.1 : false) rotate(37, 1, 2, 3) "
             "shift(0.15, 0.05, 0.2)%s")


def bodies_volumes(checker, args, work, refinements, flat="", ranks=1):
    """Relative volume errors of the two balls of Mesh/Bodies, Q2 curved,
    against twice the sphere's (flat: against the coarse polyhedra's)."""
    volumes = []
    for r in refinements:
        sets = ["Mesh/Bodies=" + TWO_BALLS % (flat, flat),
                "Discretization/Finite element degree=2",
                "Mesh/Global refinements=%d" % r, "Output/Probe points="]
        command = sc.on_ranks(sc.vbe_command(args.vbe, "validate", BALL,
                                             sets), ranks, args.mpiexec)
        result = sc.run(command, work, timeout=300, echo=False)
        sc.require_success(checker, result, "vbe validate two balls")
        volumes.append(float(VOLUME.search(result.stdout).group(1)))
    errors = [abs(v - 2 * BALL_VOLUME) / (2 * BALL_VOLUME) for v in volumes]
    print("two balls%s on %d rank(s), Q2 curved: relative volume errors %s"
          % (" flat()" if flat else "", ranks, errors), flush=True)
    return volumes, errors


def curved_bodies(checker, args, work, single_ball_errors):
    _, errors = bodies_volumes(checker, args, work, (1, 2, 3))
    for r, (two, one) in enumerate(zip(errors, single_ball_errors), 1):
        # The same ball twice (one turned): its error, to round-off.
        checker.check(abs(two - one) <= 1e-10, "two balls of Mesh/Bodies, "
                      "%d refinements: relative volume error %.12g = the one "
                      "ball's %.12g" % (r, two, one))
    flat, _ = bodies_volumes(checker, args, work, (0, 2), " flat()")
    checker.check(abs(flat[1] - flat[0]) <= 1e-12 * flat[0], "two balls "
                  "flat(): refined twice, volume %.15g = the coarse "
                  "polyhedra's %.15g" % (flat[1], flat[0]))
    # hyper_ball's coarse outer faces are the faces of the cube inscribed
    # in the sphere, of side 2 r / sqrt(3).
    cubes = 2 * (2 * 0.1 / math.sqrt(3)) ** 3
    checker.check(abs(flat[0] - cubes) <= 1e-12 * cubes, "two balls flat(): "
                  "volume %.15g = two inscribed cubes' %.15g" % (flat[0],
                                                                  cubes))
    if args.mpiexec:
        _, two_ranks = bodies_volumes(checker, args, work, (2,), ranks=2)
        checker.check(abs(two_ranks[0] - errors[1]) <= 1e-12, "two balls on "
                      "2 ranks, 2 refinements: %.15g = one rank's %.15g" % (
                          two_ranks[0], errors[1]))


def curved_output(checker, args, work):
    """The Q2 ball's VTU: Lagrange hexahedra (VTK type 72) whose every
    boundary point, vertices and the mapped mid-edge and mid-face points,
    lies on the sphere (to the float32 of VTU points)."""
    if not sc.has_module("vtk"):
        print("vtk not importable: the VTU check is skipped", flush=True)
        return
    import vtk
    out, _ = sc.run_scene(checker, args.vbe, BALL, work, "ball_output", [
        "Mesh/Generator arguments=0, 0, 0.15 : 0.1 : false",
        "Discretization/Finite element degree=2",
        "Mesh/Global refinements=1", "Time/End time=0.001",
        "Output/Probe points="])
    reader = vtk.vtkXMLUnstructuredGridReader()
    reader.SetFileName(os.path.join(out, "solution-00000.vtu"))
    reader.Update()
    grid = reader.GetOutput()
    types = {grid.GetCellType(c) for c in range(grid.GetNumberOfCells())}
    checker.check(types == {72}, "ball output: VTK cell types %s = "
                  "{72, Lagrange hexahedron}" % sorted(types))
    radii = [math.dist(grid.GetPoint(i), (0, 0, 0.15))
             for i in range(grid.GetNumberOfPoints())]
    outer = [r for r in radii if r > 0.09]
    checker.check(outer and max(abs(r - 0.1) for r in outer) < 1e-6,
                  "ball output: all %d points near the surface lie on the "
                  "sphere (largest distance %.3g m)" % (
                      len(outer), max(abs(r - 0.1) for r in outer)))


DISC = os.path.join(os.path.dirname(os.path.abspath(__file__)),
                       "quarter_disc.prm")
DISC_AREA = math.pi / 4.0
AREA = re.compile(r"mesh: .*, area ([-+0-9.eE]+) m\^2")


def disc_areas(checker, args, work, order, sizes, refinements=0, ranks=1):
    """Area of the quarter disc gmsh meshes at run time (quad9 cells for
    order 2), relative errors per mesh size."""
    errors = []
    for size in sizes:
        sets = ["Mesh/Mesh size=%g" % size,
                "Mesh/Mesh element order=%d" % order,
                "Mesh/Global refinements=%d" % refinements]
        command = sc.on_ranks(sc.vbe_command(args.vbe, "validate", DISC,
                                             sets), ranks, args.mpiexec)
        result = sc.run(command, work, timeout=300, echo=False)
        sc.require_success(checker, result, "vbe validate disc")
        errors.append(abs(float(AREA.search(result.stdout).group(1)) -
                          DISC_AREA) / DISC_AREA)
    print("disc order %d, refinements %d: relative area errors %s rates "
          "%s" % (order, refinements, errors, rates(errors)), flush=True)
    return errors


def cylinder_volumes(checker, args, work, geometry="quarter_cylinder.geo",
                     ranks=1):
    """Cells of order 2 (hex27, or tet10 for the _tets geometry): the
    quarter cylinder's volume from the curved cells, against order 1's, at
    0 and 1 refinements."""
    errors = {}
    for order in (1, 2):
        for refinements in (0, 1):
            sets = ["Dimension=3",
                    "Mesh/File=" + geometry, "Mesh/Mesh size=0.25",
                    "Mesh/Mesh recombine=none",
                    "Mesh/Mesh element order=%d" % order,
                    "Mesh/Global refinements=%d" % refinements,
                    "Boundary conditions/Clamped boundary ids=1"]
            command = sc.on_ranks(sc.vbe_command(args.vbe, "validate", DISC,
                                                 sets), ranks, args.mpiexec)
            result = sc.run(command, work, timeout=300, echo=False)
            sc.require_success(checker, result, "vbe validate " + geometry)
            volume = float(VOLUME.search(result.stdout).group(1))
            errors[(order, refinements)] = abs(volume - math.pi / 8) / (
                math.pi / 8)
    print("%s on %d rank(s), relative volume errors (order, refinements): "
          "%s" % (geometry, ranks, errors), flush=True)
    checker.check(errors[(2, 0)] < errors[(1, 0)] / 1000, "%s: order 2 "
                  "volume error %.3g < order 1's %.3g / 1000" % (
                      geometry, errors[(2, 0)], errors[(1, 0)]))
    checker.check(abs(errors[(2, 1)] - errors[(2, 0)]) <= 1e-12, "%s: "
                  "refining the order-2 mesh keeps its volume (%.15g, %.15g)"
                  % (geometry, errors[(2, 0)], errors[(2, 1)]))
    return errors


def gmsh_second_order(checker, args, work):
    """Order-2 gmsh cells are curved: the area converges faster with the
    gmsh mesh size than with order 1 (h^2), and refining the order-2 mesh
    keeps its (curved) geometry: the area does not move away."""
    sizes = (0.2, 0.1, 0.05)
    first = disc_areas(checker, args, work, 1, sizes)
    second = disc_areas(checker, args, work, 2, sizes)
    checker.check(abs(rates(first)[-1] - 2) <= 0.4,
                  "disc, gmsh order 1: rate %.3f ~ 2" % rates(first)[-1])
    checker.check(rates(second)[-1] >= 3.3,
                  "disc, gmsh order 2: rate %.3f >= 3.3" % rates(second)[-1])
    refined = disc_areas(checker, args, work, 2, (0.2,), 2)
    # The refined cells carry their coarse cell's biquadratic map, whose
    # area QGauss(3) integrates exactly on either mesh.
    checker.check(abs(refined[0] - second[0]) <= 1e-12,
                  "disc, gmsh order 2 refined twice: area error %.15g = "
                  "the coarse mesh's %.15g" % (refined[0], second[0]))
    if args.mpiexec:
        # Each rank's refined cells find their coarse cell's map by index.
        two = disc_areas(checker, args, work, 2, (0.2,), 2, ranks=2)
        checker.check(abs(two[0] - refined[0]) <= 1e-12, "disc, gmsh order "
                      "2 refined twice on 2 ranks: area error %.15g = one "
                      "rank's %.15g" % (two[0], refined[0]))


def lame_error(checker, args, work, degree, geometry, r, ranks=1):
    label = "lame_q%d_%s_r%d_np%d" % (degree, geometry, r, ranks)
    out, _ = sc.run_scene(checker, args.vbe, args.scene, work, label, [
        "Discretization/Finite element degree=%d" % degree,
        "Discretization/Geometry=" + geometry,
        "Mesh/Global refinements=%d" % r], ranks, args.mpiexec, timeout=600)
    row = sc.statistics(out)[-1]
    checker.check(row["converged"] == 1, label + ": converged")
    return row["exact_l2_error"]


def main():
    p = sc.parser(__doc__, scene=True)
    p.add_argument("--mpiexec", default=None)
    args = sc.parse(p)
    checker, work = sc.begin("curved_geometry", args)

    q1 = ball_volumes(checker, args, work, 1, "curved", (1, 2, 3))
    q2 = ball_volumes(checker, args, work, 2, "curved", (1, 2, 3))
    q2_straight = ball_volumes(checker, args, work, 2, "straight", (1, 2, 3))
    checker.check(abs(rates(q1)[-1] - 2) <= 0.3,
                  "ball volume, Q1: rate %.3f ~ 2" % rates(q1)[-1])
    checker.check(abs(rates(q2)[-1] - 4) <= 0.3,
                  "ball volume, Q2 curved: rate %.3f ~ 4" % rates(q2)[-1])
    checker.check(abs(rates(q2_straight)[-1] - 2) <= 0.3,
                  "ball volume, Q2 straight: rate %.3f ~ 2" %
                  rates(q2_straight)[-1])
    checker.check(q2[-1] < 1e-4, "ball volume, Q2 curved at 3 refinements: "
                  "relative error %.3g < 1e-4" % q2[-1])

    curved_bodies(checker, args, work, q2)
    curved_output(checker, args, work)
    gmsh_second_order(checker, args, work)
    cylinder_volumes(checker, args, work)
    tets = cylinder_volumes(checker, args, work, "quarter_cylinder_tets.geo")
    if args.mpiexec:
        two = cylinder_volumes(checker, args, work,
                               "quarter_cylinder_tets.geo", ranks=2)
        checker.check(abs(two[(2, 1)] - tets[(2, 1)]) <= 1e-12, "tet10 "
                      "refined once on 2 ranks: volume error %.15g = one "
                      "rank's %.15g" % (two[(2, 1)], tets[(2, 1)]))

    levels = (1, 2, 3)
    lame = {}
    for degree, geometry in ((1, "curved"), (2, "curved"), (2, "straight")):
        lame[(degree, geometry)] = [lame_error(checker, args, work, degree,
                                               geometry, r) for r in levels]
        print("Lame Q%d %s: L2 errors %s rates %s" % (
            degree, geometry, lame[(degree, geometry)],
            rates(lame[(degree, geometry)])), flush=True)
    for (degree, geometry), expected in (((1, "curved"), 2),
                                         ((2, "curved"), 3),
                                         ((2, "straight"), 2)):
        rate = rates(lame[(degree, geometry)])[-1]
        checker.check(abs(rate - expected) <= 0.3, "Lame Q%d %s: rate %.3f ~ "
                      "%d" % (degree, geometry, rate, expected))
    checker.check(lame[(2, "curved")][-1] < lame[(2, "straight")][-1] / 20,
                  "Lame Q2: curved cells at least 20x more accurate than "
                  "straight ones at 3 refinements (%.3g vs %.3g)" % (
                      lame[(2, "curved")][-1], lame[(2, "straight")][-1]))
    if args.mpiexec:
        two = lame_error(checker, args, work, 2, "curved", 2, 2, )
        one = lame[(2, "curved")][1]
        checker.check(sc.close(two, one, 1e-8, 0), "Lame Q2 curved on 2 "
                      "ranks: error %.12g = one rank's %.12g" % (two, one))
    checker.finish()


if __name__ == "__main__":
    main()
