#!/usr/bin/env python3
"""Every 2D/3D volume generator of deal.II runs in vbe, or is refused.

For each generator of GridGenerator::generate_from_name_and_arguments that
makes a 2D or 3D volume mesh (deal.II 9.4), the free spinning body of
tests/scenes/generators.prm takes one step at one and at two global
refinements on one rank, and (--ranks 2) at two refinements on two. Each run must exit 0 with a converged
step and min J > 0, or (for generators deal.II does not implement in that
dimension) exit nonzero with one line on stderr; never a crash. Where the
volume is known in closed form, the volume the cells integrate to (the
`mesh:` line) must approach it at the rate of straight-sided Q1 cells with
vertices on the manifold, O(h^2): a manifold lost on the way (the bug of
issue 27: a copied TransfiniteInterpolationManifold that still read the
triangulation it was made on) would freeze or break it.
"""

import math
import os
import re

import scene_common as sc

PI = math.pi

# (name, {dim: (arguments, exact volume or None)}); a dim missing from the
# dict is one deal.II does not implement: vbe must refuse it in one line.
GENERATORS = [
    ("hyper_cube", {2: ("0 : 1 : false", 1.0), 3: ("0 : 1 : false", 1.0)}),
    ("subdivided_hyper_cube", {2: ("2 : 0 : 1 : false", 1.0),
                               3: ("2 : 0 : 1 : false", 1.0)}),
    ("hyper_rectangle", {2: ("0, 0 : 1, 0.5 : false", 0.5),
                         3: ("0, 0, 0 : 1, 0.5, 0.5 : false", 0.25)}),
    ("subdivided_hyper_rectangle", {
        2: ("2, 1 : 0, 0 : 1, 0.5 : false", 0.5),
        3: ("2, 1, 1 : 0, 0, 0 : 1, 0.5, 0.5 : false", 0.25)}),
    ("cheese", {2: ("2, 2", 21.0), 3: ("1, 1, 1", None)}),
    ("general_cell", {2: ("0, 0; 1, 0; 0, 1; 1.2, 1.1 : false", None),
                      3: ("0, 0, 0; 1, 0, 0; 0, 1, 0; 1, 1, 0; "
                          "0, 0, 1; 1, 0, 1; 0, 1, 1; 1, 1, 1 : false", 1.0)}),
    ("hyper_cross", {2: ("1, 1, 1, 1 : false", 5.0),
                     3: ("1, 1, 1, 1, 1, 1 : false", 7.0)}),
    ("simplex", {2: ("0, 0; 1, 0; 0, 1", 0.5),
                 3: ("0, 0, 0; 1, 0, 0; 0, 1, 0; 0, 0, 1", 1.0 / 6.0)}),
    ("plate_with_a_hole", {
        2: ("0.4 : 1 : 2 : 2 : 1 : 1 : 0, 0 : 0 : 1 : 1 : 2 : false",
            4.0 * 6.0 - PI * 0.16),
        3: ("0.4 : 1 : 2 : 2 : 1 : 1 : 0, 0, 0 : 0 : 1 : 1 : 2 : false",
            4.0 * 6.0 - PI * 0.16)}),
    ("channel_with_cylinder", {
        2: ("0.03 : 2 : 2.0 : false", 2.2 * 0.41 - PI * 0.05 ** 2),
        3: ("0.03 : 2 : 2.0 : false", (2.2 * 0.41 - PI * 0.05 ** 2) * 0.41)}),
    ("enclosed_hyper_cube", {2: ("0 : 1 : 0.5 : false", 4.0),
                             3: ("0 : 1 : 0.5 : false", 8.0)}),
    ("hyper_ball", {2: ("0, 0 : 1 : false", PI),
                    3: ("0, 0, 0 : 1 : false", 4 * PI / 3)}),
    ("hyper_ball_balanced", {2: ("0, 0 : 1", PI),
                             3: ("0, 0, 0 : 1", 4 * PI / 3)}),
    ("quarter_hyper_ball", {2: ("0, 0 : 1", PI / 4),
                            3: ("0, 0, 0 : 1", PI / 6)}),
    ("half_hyper_ball", {2: ("0, 0 : 1", PI / 2),
                         3: ("0, 0, 0 : 1", 2 * PI / 3)}),
    ("cylinder", {2: ("1 : 1", 4.0), 3: ("1 : 1", 2 * PI)}),
    ("subdivided_cylinder", {3: ("2 : 1 : 1", 2 * PI)}),
    ("truncated_cone", {2: ("1 : 0.5 : 1", 3.0),
                        3: ("1 : 0.5 : 1", 2 * PI / 3 * (1 + 0.5 + 0.25))}),
    ("pipe_junction", {3: ("-2, 0, 0 : 1; 0, 2, 0 : 1; 2, 0, 0 : 1 = "
                           "0, 0, 0 : 1 = 0.5", None)}),
    ("hyper_L", {2: ("-1 : 1 : false", 3.0), 3: ("-1 : 1 : false", 7.0)}),
    ("hyper_cube_slit", {2: ("-1 : 1 : false", 4.0)}),
    ("hyper_shell", {2: ("0, 0 : 0.5 : 1 : 0 : false", PI * 0.75),
                     3: ("0, 0, 0 : 0.5 : 1 : 0 : false",
                         4 * PI / 3 * 0.875)}),
    ("half_hyper_shell", {2: ("0, 0 : 0.5 : 1 : 0 : false", PI * 0.375),
                          3: ("0, 0, 0 : 0.5 : 1 : 0 : false",
                              2 * PI / 3 * 0.875)}),
    ("quarter_hyper_shell", {2: ("0, 0 : 0.5 : 1 : 0 : false", PI * 0.1875),
                             3: ("0, 0, 0 : 0.5 : 1 : 0 : false",
                                 PI / 6 * 0.875)}),
    ("eccentric_hyper_shell", {2: ("0, 0 : 0.1, 0 : 0.4 : 1 : 0",
                                   PI * (1 - 0.16)),
                               3: ("0, 0, 0 : 0.1, 0, 0 : 0.4 : 1 : 0",
                                   4 * PI / 3 * (1 - 0.064))}),
    ("cylinder_shell", {3: ("1 : 0.5 : 1 : 0 : 0", PI * 0.75)}),
    ("hyper_cube_with_cylindrical_hole", {
        2: ("0.25 : 1 : 1 : 1 : false", 4 - PI / 16),
        3: ("0.25 : 1 : 1 : 1 : false", 4 - PI / 16)}),
    ("concentric_hyper_shells", {
        2: ("0, 0 : 0.5 : 1 : 2 : 0 : 0 : false", PI * 0.75),
        3: ("0, 0, 0 : 0.5 : 1 : 2 : 0 : 0 : false", 4 * PI / 3 * 0.875)}),
    ("moebius", {3: ("16 : 0 : 2 : 0.4", None)}),
    ("torus", {3: ("1 : 0.3 : 6 : 6.283185307179586", 2 * PI ** 2 * 0.09)}),
]

REFINEMENTS = (1, 2)
MESH_LINE = re.compile(r"mesh: (\d+) cells, \d+ dofs, .*, (?:area|volume) "
                       r"([-+0-9.eE]+) m\^")


def one_run(checker, args, work, dim, name, arguments, refinements, ranks):
    """vbe run of one case; the integrated volume, None if refused."""
    label = "%s_%dd_r%d_np%d" % (name, dim, refinements, ranks)
    out = os.path.join(work, label)
    sets = ["Dimension=%d" % dim, "Mesh/Generator=" + name,
            "Mesh/Generator arguments=" + arguments,
            "Mesh/Global refinements=%d" % refinements,
            "Initial conditions/Initial velocity=" +
            ("-y; x" if dim == 2 else "-y; x; 0"),
            "Output/Directory=" + out]
    command = sc.on_ranks(sc.vbe_command(args.vbe, "run", args.scene, sets),
                          ranks, args.mpiexec)
    result = sc.run(command, work, timeout=600, echo=False)
    if result.returncode != 0:
        checker.check(False, "%s: exit %d\n%s" % (
            label, result.returncode, result.stderr[-2000:]))
        return None
    rows = sc.statistics(out)
    checker.check(len(rows) == 2 and rows[-1]["converged"] == 1,
                  "%s: the step converged" % label)
    checker.check(rows[-1]["min_J"] > 0, "%s: min J = %g > 0" % (
        label, rows[-1]["min_J"]))
    match = MESH_LINE.search(result.stdout)
    if not checker.check(match is not None, "%s: a mesh line" % label):
        return None
    return float(match.group(2))


def refused(checker, args, work, dim, name):
    """A generator deal.II lacks in dim: one line on stderr, exit != 0."""
    sets = ["Dimension=%d" % dim, "Mesh/Generator=" + name,
            "Mesh/Generator arguments=1 : 1",
            "Initial conditions/Initial velocity=" +
            ("-y; x" if dim == 2 else "-y; x; 0"),
            "Output/Directory=" +
            os.path.join(work, "refused_%s_%dd" % (name, dim))]
    result = sc.run(sc.vbe_command(args.vbe, "validate", args.scene, sets),
                    work, timeout=60, echo=False)
    lines = [l for l in result.stderr.splitlines() if l.strip()]
    checker.check(result.returncode not in (0,) and result.returncode < 128
                  and len(lines) == 1 and "Mesh/Generator" in lines[0],
                  "%s in %dD: refused in one line (exit %d, stderr %r)" % (
                      name, dim, result.returncode, result.stderr[-500:]))


def main():
    p = sc.parser(__doc__, scene=True)
    p.add_argument("--mpiexec", default="mpirun")
    p.add_argument("--ranks", type=int, default=1)
    p.add_argument("--dimension", type=int, choices=(2, 3), required=True)
    args = sc.parse(p)
    checker, work = sc.begin("generators_%dd_np%d" % (args.dimension,
                                                      args.ranks), args)
    dim = args.dimension
    for name, cases in GENERATORS:
        if dim not in cases:
            refused(checker, args, work, dim, name)
            continue
        arguments, exact = cases[dim]
        # Two ranks: twice refined only (the volume's rate is one rank's
        # check; the runs cost a process start each).
        levels = REFINEMENTS if args.ranks == 1 else REFINEMENTS[-1:]
        volumes = [one_run(checker, args, work, dim, name, arguments, r,
                           args.ranks) for r in levels]
        if args.ranks > 1 and exact is not None and volumes[0] is not None:
            checker.check(abs(volumes[0] - exact) / exact <= 0.1,
                          "%s %dD on %d ranks: volume %.15g within 10%% of "
                          "%.15g" % (name, dim, args.ranks, volumes[0], exact))
            continue
        if exact is None or None in volumes:
            continue
        errors = [abs(v - exact) / exact for v in volumes]
        print("%-34s %dD volumes %s exact %.10g errors %s" % (
            name, dim, volumes, exact, errors), flush=True)
        # Straight cells with vertices on the manifold: O(h^2), a factor 4
        # per refinement (2 asserted, for coarse meshes not yet asymptotic);
        # flat domains are exact to round-off (the line has 15 digits) at every refinement.
        checker.check(errors[1] <= 1e-13 or errors[1] <= 0.5 * errors[0],
                      "%s %dD: volume error %.3g -> %.3g under refinement" % (
                          name, dim, errors[0], errors[1]))
        checker.check(errors[1] <= 0.1, "%s %dD: volume %.15g within 10%% "
                      "of %.10g" % (name, dim, volumes[1], exact))
    checker.finish()


if __name__ == "__main__":
    main()
