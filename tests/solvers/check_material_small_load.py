#!/usr/bin/python3
"""material_small_load_agreement: all six models agree at small strain.

The default cantilever (coarse 8 x 1 x 1 Q2 mesh) solved quasi-statically in
one load step (Time/Quasi-static = true, Time step = End time = 1) under a
gravity scaled down from 9.81 to G = 1.3e-3 m/s^2, once per model.

Scales (E = 2e6 Pa, rho = 1000 kg/m^3, L = 1 m, b = h = 0.1 m):
  * Euler-Bernoulli tip deflection delta = q L^4 / (8 E I) with q = rho G b h,
    I = b h^3 / 12:  delta = 3 rho G L^4 / (2 E h^2) = 9.75e-5 m ~ 1e-4 L;
  * largest bending strain (at the clamp) eps = 3 rho G L^2 / (E h) = 2e-5;
  * tip rotation theta = 4 delta / (3 L) = 1.3e-4.

Checks
  * every model: exit 0, the step converged, min_J > 0;
  * the tip deflections u_z of all six models agree within 1% of each
    other (max - min <= 1e-2 * max |u_z|) and are nonzero: within 5% of
    the Euler-Bernoulli delta. Why 1%: all six energies have the same
    expansion psi = mu eps:eps + lambda/2 tr(eps)^2 + O(|F - I|^3) about
    F = I (stable Neo-Hookean through its mu' = 4/3 mu, lambda' = lambda +
    5/6 mu reparametrization), so their discrete static problems share the
    same linearization and the same discretization error, and their
    solutions differ only at second order: relative O(eps) from the cubic
    terms of the energies (~2e-5) and O(theta^2) ~ 2e-8 from the rotation
    that the linear model does not filter out. Even with a constant of 10
    that is <= 2e-4, so 1% leaves a margin of >= 50 over any correct set of
    models, while a wrong small-strain limit of one model (mu for 2 mu, a
    Lame map error, SNH without its rescaling: O(10%) stiffness changes)
    fails it. The 5% to beam theory covers what the 3D FE solution adds to
    Euler-Bernoulli: shear deflection (E/G)(h/L)^2/(3 k) ~ +1%, the Poisson
    restraint at the clamp and the coarse mesh (~1% each);
  * second order made visible: at the probe (the centre of the tip face, on
    the neutral axis) linear elasticity gives u_x = 0 by the symmetry of the
    section (|u_x| <= 1e-3 s, s below; measured ~1e-19 m), while the four
    finite-strain models give the geometric shortening of a bent
    inextensible beam, u_x = -1/2 int w'^2 dx = -(4/7) delta^2 / L
    (= s ~ 5.3e-9 m for the Euler-Bernoulli w(x) of a uniform load), within
    20%: their constitutive second-order terms add axial strains ~eps^2 ~
    4e-10, i.e. up to ~8% of s, and the mesh ~1%.

The solver stops at |g| <= max(1e-9 |g_0|, 1e-10 N); with |g_0| ~ 1e-3 N
the absolute test decides, i.e. ~1e-7 relative: far below every bound
above.
"""

import os
import sys

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import solver_common as common  # noqa: E402
from solver_common import sc  # noqa: E402

MODELS = ("linear", "stvk", "neo_hookean", "stable_neo_hookean",
          "fixed_corotated", "decoupled_neo_hookean")
G = 1.3e-3
E, RHO, L, H = 2e6, 1000.0, 1.0, 0.1   # of default.prm
DELTA_BEAM = 3 * RHO * G * L ** 4 / (2 * E * H ** 2)
AGREEMENT = 1e-2
BEAM_THEORY = 5e-2
SHORTENING = 0.2


def main():
    args = common.arguments(__doc__)
    c, work = sc.begin("material_small_load_agreement", args)
    tips = {}
    for model in MODELS:
        run = common.run_vbe(c, args.vbe, args.scene, work, model,
                             [common.COARSE_MESH,
                              "Time/Quasi-static=true",
                              "Time/Time step=1", "Time/End time=1",
                              "Loads/Gravity=0, 0, -%g" % G,
                              "Materials/Material 0/Model=" + model])
        if common.check_every_step_converged(c, run, 1):
            tips[model] = run.final_probe(0)
            print("%s: tip u = (%.9g, %.3g, %.9g) m, |g| = %.3g N"
                  % (model, tips[model]["ux"], tips[model]["uy"],
                     tips[model]["uz"], run.stats[-1]["gradient_norm"]),
                  flush=True)
    if len(tips) != len(MODELS):
        c.finish()

    uz = [tips[m]["uz"] for m in MODELS]
    spread = max(uz) - min(uz)
    magnitude = max(abs(u) for u in uz)
    c.check(spread <= AGREEMENT * magnitude,
            "tip u_z of the models differ by %.3g m = %.3g relative (> %g): "
            "%s" % (spread, spread / max(magnitude, 1e-300), AGREEMENT,
                    ", ".join("%s %.9g" % (m, tips[m]["uz"]) for m in MODELS)))
    for m in MODELS:
        c.check(tips[m]["uz"] < 0 and
                abs(-tips[m]["uz"] - DELTA_BEAM) <= BEAM_THEORY * DELTA_BEAM,
                "%s: tip u_z = %.6g m, expected -%.6g m (Euler-Bernoulli) "
                "within %g%%" % (m, tips[m]["uz"], DELTA_BEAM,
                                 100 * BEAM_THEORY))
    print("tip u_z: spread %.3g relative (bound %g); Euler-Bernoulli "
          "%.6g m, FE %.6g m" % (spread / magnitude, AGREEMENT, -DELTA_BEAM,
                                 uz[0]), flush=True)

    for m in MODELS:
        delta = -tips[m]["uz"]
        s = 4.0 / 7.0 * delta ** 2 / L
        ux = tips[m]["ux"]
        if m == "linear":
            c.check(abs(ux) <= 1e-3 * s,
                    "linear: tip u_x = %.3g m on the neutral axis, expected "
                    "0 (|u_x| <= %.3g)" % (ux, 1e-3 * s))
        else:
            c.check(abs(-ux - s) <= SHORTENING * s,
                    "%s: tip u_x = %.6g m, expected the geometric shortening "
                    "-(4/7) delta^2 / L = %.6g m within %g%%"
                    % (m, ux, -s, 100 * SHORTENING))
        print("%s: u_x / (-(4/7) delta^2 / L) = %.4f" % (m, -ux / s),
              flush=True)
    c.finish()


if __name__ == "__main__":
    main()
