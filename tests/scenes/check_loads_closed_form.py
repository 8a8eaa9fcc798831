#!/usr/bin/python3
"""scene_loads_closed_form: traction, pressure and body force reproduce
closed-form small-strain answers, on hexahedra and on simplices.

A bar of length L = 1 (cross-section 0.1 x 0.1, or 0.1 high in 2D plane
strain), linear elastic with E = 1e6 Pa and nu = 0, quasi-static, clamped
at x = 0. With nu = 0 the uniaxial field u = (u_x(x), 0, 0) satisfies the
clamp and leaves the lateral faces free, so it is the exact solution:

  * end traction t_x = 1e3 t on x = L (t the time): u_x = t_x x / E, the
    bar's F L / (E A) at the tip, linear in x;
  * end pressure p = 2e3 on x = L (pushing in, along -N = -e_x):
    u_x = -p x / E;
  * uniform body force b_x = 5e3 N/m^3: u_x = b (L x - x^2 / 2) / E,
    quadratic in x (Q2/P2 only).

Each field lies in the finite element space (linear: Q1/P1, quadratic:
Q2/P2), so Galerkin reproduces it exactly: the probes must match to the
solver's tolerance (relative 1e-7 here; the linear solve is direct and one
Newton step solves the quadratic potential), at every step of the
traction ramp (t = 0.5, 1), and the lateral displacements must vanish.
"""

import os
import sys

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import scene_common as sc  # noqa: E402

E = 1e6


def scene(dim, cell_type, degree, loads):
    if dim == 3:
        mesh = "4, 1, 1 : 0, 0, 0 : 1, 0.1, 0.1 : true"
        zero, gravity, probes = "0; 0; 0", "0, 0, 0", \
            "1, 0.05, 0.05; 0.5, 0.05, 0.05"
    else:
        mesh = "4, 1 : 0, 0 : 1, 0.1 : true"
        zero, gravity, probes = "0; 0", "0, 0", "1, 0.05; 0.5, 0.05"
    return """set Dimension = %d
subsection Mesh
  set Generator arguments = %s
  set Cell type = %s
end
subsection Discretization
  set Finite element degree = %d
end
subsection Materials
  subsection Material 0
    set Model = linear
    set Young's modulus = %g
    set Poisson's ratio = 0
  end
end
subsection Boundary conditions
  set Clamped boundary ids = 0
  set Prescribed displacement = %s
end
subsection Loads
  set Gravity = %s
%s
end
subsection Time
  set Quasi-static = true
  set Time step = 0.5
  set End time = 1
end
subsection Nonlinear solver
  set Tolerance = 1e-12
end
subsection Output
  set Quiet = true
  set Interval = 0
  set Probe points = %s
end
""" % (dim, mesh, cell_type, degree, E, zero, gravity, loads, probes)


def components(dim, x_value):
    return "; ".join([x_value] + ["0"] * (dim - 1))


CASES = {
    # name: (loads text(dim), degree, u_x(x, t))
    "traction": (lambda d: "  subsection Traction\n    set Boundary ids = 1\n"
                 "    set Traction = %s\n  end" % components(d, "1e3*t"),
                 1, lambda x, t: 1e3 * t * x / E),
    "pressure": (lambda d: "  subsection Pressure\n    set Boundary ids = 1\n"
                 "    set Pressure = 2e3\n  end",
                 1, lambda x, t: -2e3 * x / E),
    "body_force": (lambda d: "  set Body force = %s" % components(d, "5e3"),
                   2, lambda x, t: 5e3 * (x - x * x / 2) / E),
}


def main():
    args = sc.parse(sc.parser(__doc__))
    c, work = sc.begin("scene_loads_closed_form", args)
    for name, (loads, degree, exact) in CASES.items():
        for dim in (2, 3):
            for cell_type in ("hypercube", "simplex"):
                label = "%s_%dd_%s" % (name, dim, cell_type)
                path = sc.write_text(os.path.join(work, label + ".prm"),
                                     scene(dim, cell_type, degree, loads(dim)))
                out, _ = sc.run_scene(c, args.vbe, path, work, label)
                stats = sc.statistics(out)
                c.check(len(stats) == 3 and all(r["converged"] == 1
                                                for r in stats[1:]),
                        "%s: expected 2 converged steps" % label)
                rows = sc.probes(out)
                for r in rows:
                    if r["step"] == 0:
                        continue
                    x = 1.0 if r["probe"] == 0 else 0.5
                    want = exact(x, r["time"])
                    c.check(sc.close(r["ux"], want, 1e-7, 1e-14),
                            "%s t = %g x = %g: u_x = %.12g, exact %.12g"
                            % (label, r["time"], x, r["ux"], want))
                    lateral = [r[k] for k in ("uy", "uz") if k in r]
                    c.check(all(abs(v) < 1e-7 * abs(want) + 1e-14
                                for v in lateral),
                            "%s t = %g x = %g: lateral displacement %r "
                            "(nu = 0: none)" % (label, r["time"], x, lateral))
    c.finish()


if __name__ == "__main__":
    main()
