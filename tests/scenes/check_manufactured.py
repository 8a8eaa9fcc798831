#!/usr/bin/python3
"""scene_manufactured_solution: a known static solution, its body force and
its boundary values; Output/Exact displacement reports the L2 error.

Linear elasticity (E = 1e6, nu = 0.3, so mu = E / 2.6) on the box
[0,1] x [0,0.5] x [0,0.4] with u = (a y^2, 0, 0), a = 1e-3, prescribed on
every face: eps_xy = a y, tr eps = 0, sigma_xy = 2 mu a y, so
-div sigma = (-2 mu a, 0, 0) is the body force that makes u the solution.
Checks

  * Q2 and P2 (on the box split into tetrahedra) contain u: exact_l2_error
    is at round-off (< 1e-9 of ||u||_L2 ~ 4e-5 m; Q1 is at 1e-2);
  * Q1 does not: its error is positive and falls by 4 (order 2, the L2
    rate of linear elements) from 4 x 2 x 2 to 8 x 4 x 4 cells, within
    [3.2, 4.8];
  * the error column is -1 when the scene gives no exact solution.
"""

import os
import sys

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import scene_common as sc  # noqa: E402

A, E, NU = 1e-3, 1e6, 0.3
MU = E / (2 * (1 + NU))
SCENE = """subsection Mesh
  set Generator arguments = %s : 0, 0, 0 : 1, 0.5, 0.4 : true
  set Cell type = %s
end
subsection Discretization
  set Finite element degree = %d
end
subsection Materials
  subsection Material 0
    set Model = linear
    set Young's modulus = %g
    set Poisson's ratio = %g
  end
end
subsection Boundary conditions
  set Clamped boundary ids =
  set Prescribed boundary ids = 0, 1, 2, 3, 4, 5
  set Prescribed displacement = %g*y^2; 0; 0
end
subsection Loads
  set Gravity = 0, 0, 0
  set Body force = %.17g; 0; 0
end
subsection Time
  set Quasi-static = true
  set Time step = 1
  set End time = 1
end
subsection Nonlinear solver
  set Tolerance = 1e-12
end
subsection Output
  set Quiet = true
  set Exact displacement = %s
end
"""


def run(c, vbe, work, label, cells, cell_type, degree, exact="%g*y^2; 0; 0" % A):
    path = sc.write_text(os.path.join(work, label + ".prm"), SCENE % (
        cells, cell_type, degree, E, NU, A, -2 * MU * A, exact))
    out, _ = sc.run_scene(c, vbe, path, work, label)
    rows = sc.statistics(out)
    c.check(rows[-1]["converged"] == 1, label + ": did not converge")
    return rows[-1]["exact_l2_error"]


def main():
    args = sc.parse(sc.parser(__doc__))
    vbe = args.vbe
    c, work = sc.begin("scene_manufactured_solution", args)
    norm = A * (0.5 ** 5 / 5 * 0.4) ** 0.5  # ||a y^2||_L2 over the box
    for label, cell_type in (("q2", "hypercube"), ("p2", "simplex")):
        e = run(c, vbe, work, label, "2, 1, 1", cell_type, 2)
        print("%s: exact_l2_error %.3g (||u|| %.3g)" % (label, e, norm))
        c.check(0 <= e < 1e-9 * norm,
                "%s reproduces u: error %.3g, expected round-off" % (label, e))
    coarse = run(c, vbe, work, "q1_coarse", "4, 2, 2", "hypercube", 1)
    fine = run(c, vbe, work, "q1_fine", "8, 4, 4", "hypercube", 1)
    print("Q1: %.4g -> %.4g, ratio %.3f" % (coarse, fine, coarse / fine))
    c.check(coarse > 0 and fine > 0 and 3.2 <= coarse / fine <= 4.8,
            "Q1 error %.3g -> %.3g: ratio %.3f outside [3.2, 4.8]"
            % (coarse, fine, coarse / max(fine, 1e-300)))
    none = run(c, vbe, work, "no_exact", "2, 1, 1", "hypercube", 1, exact="")
    c.check(none == -1, "no exact solution: exact_l2_error %r, expected -1" % none)
    c.finish()


if __name__ == "__main__":
    main()
