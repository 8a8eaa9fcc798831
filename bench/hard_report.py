"""Cases, pass criteria and the report of bench/hard_cases (standard
library; matplotlib only for the energy plot)."""
import math
import os

from vbe_bench import vt

KEEP = ("step", "time", "dt", "newton_iterations", "linear_iterations",
        "retries", "gradient_norm", "elastic_energy", "kinetic_energy",
        "gravitational_energy", "total_energy", "min_J", "converged",
        "wall_seconds", "projected_fallbacks", "regularized_fallbacks",
        "gradient_fallbacks", "feasibility_cuts", "barrier_energy",
        "min_distance", "contact_force", "momentum_x", "momentum_y",
        "momentum_z", "negative_eigenvalues", "saddle_escapes")

# Every run is certified as a diagnosis that never changes it: MUMPS'
# inertia of the exact Hessian at each accepted step, no escape
# (doc/stability.md). The matrix's certified-minima column counts them.
CERTIFY = ["Nonlinear solver/Minimum certificate/Check=final",
           "Nonlinear solver/Minimum certificate/Method=inertia",
           "Nonlinear solver/Minimum certificate/Escape budget=0"]

PROJ = "Nonlinear solver/Hessian projection=quadrature_point"
BACKENDS = {
    "newton": ["Nonlinear solver/Backend=newton", PROJ],
    "kinsol-ls": ["Nonlinear solver/Backend=kinsol",
                  "Nonlinear solver/KINSOL/Strategy=linesearch", PROJ],
    "kinsol-fp-aa": ["Nonlinear solver/Backend=kinsol",
                     "Nonlinear solver/KINSOL/Strategy=fixed_point",
                     "Nonlinear solver/KINSOL/Anderson subspace size=5",
                     PROJ],
    "rol-tr": ["Nonlinear solver/Backend=rol", PROJ],
    "rol-ls": ["Nonlinear solver/Backend=rol",
               "Nonlinear solver/ROL/Step=line_search", PROJ],
}
MATERIALS = ("stable_neo_hookean", "fixed_corotated", "neo_hookean")
# Failed steps are retried with dt halved at most 6 times in the matrix
# (the scenes allow down to 1e-6 s), so that a hopeless run ends quickly.
CASES = {
    "inversion_mirror": {"scene": "inversion_mirror.prm", "kind": "recover",
                         "sets": ["Time/Minimum time step=1.5e-4"]},
    "inversion_flat": {"scene": "inversion_flat.prm", "kind": "recover",
                       "sets": ["Time/Minimum time step=1.5e-4"]},
    "inversion_point": {"scene": "inversion_point.prm", "kind": "recover",
                        "sets": ["Time/Minimum time step=3e-4"]},
    "inversion_near_flat": {"scene": "inversion_near_flat.prm",
                            "kind": "recover",
                            "sets": ["Time/Minimum time step=1.5e-4"]},
    "random_start": {"scene": "random_start.prm", "kind": "recover",
                     "sets": ["Time/Minimum time step=1.5e-4"]},
    "huge_dt_0.05": {"scene": "huge_dt.prm", "kind": "bounded",
                     "sets": ["Time/Time step=0.05",
                              "Time/Minimum time step=8e-4"]},
    "huge_dt_0.2": {"scene": "huge_dt.prm", "kind": "bounded",
                    "sets": ["Time/Time step=0.2",
                             "Time/Minimum time step=3e-3"]},
    "huge_dt_1": {"scene": "huge_dt.prm", "kind": "bounded",
                  "sets": ["Time/Time step=1", "Time/Minimum time step=0.015"]},
    "incompressible_q1_nu0.499": {
        "scene": "near_incompressible.prm", "kind": "static",
        "sets": ["Discretization/Finite element degree=1"]},
    "incompressible_q2_nu0.49": {
        "scene": "near_incompressible.prm", "kind": "static",
        "sets": ["Materials/Material 0/Poisson's ratio=0.49"]},
    "incompressible_q2_nu0.499": {"scene": "near_incompressible.prm",
                                  "kind": "static"},
    "extreme_stretch": {"scene": "extreme_stretch.prm", "kind": "prescribed",
                        "sets": ["Time/Minimum time step=8e-4"]},
    "extreme_twist": {"scene": "extreme_twist.prm", "kind": "prescribed",
                      "sets": ["Time/Minimum time step=5e-4"]},
    "contrast_cg_amg": {"scene": "stiffness_contrast.prm", "kind": "contrast",
                        "material_ids": [0, 1],
                        "sets": ["Linear solver/Solver=cg",
                                 "Linear solver/Preconditioner=amg",
                                 "Time/Minimum time step=1.5e-4"]},
    "contrast_gmres_ilu": {"scene": "stiffness_contrast.prm",
                           "kind": "contrast", "material_ids": [0, 1],
                           "sets": ["Linear solver/Solver=gmres",
                                    "Linear solver/Preconditioner=ilu",
                                    "Time/Minimum time step=1.5e-4"]},
}
# Contact (doc/contact.md): the shipped scenes in parameters/ ("dir"); the
# ball drop cut to 0.3 s (first impact, bounce, second landing).
CASES.update({
    "contact_impact": {"dir": "parameters", "scene": "contact_impact.prm",
                       "kind": "contact",
                       "sets": ["Time/Minimum time step=1.5e-3"]},
    "contact_squeeze": {"dir": "parameters", "scene": "contact_squeeze.prm",
                        "kind": "contact",
                        "sets": ["Time/Minimum time step=3e-4"]},
    "contact_ball_drop_0.3": {"dir": "parameters", "scene": "contact_ball_drop.prm",
                              "kind": "contact",
                              "sets": ["Time/End time=0.3",
                                       "Time/Minimum time step=6e-5"]},
})
# Contact between bodies (issue 24, doc/contact.md): IPC's barrier on the
# distances of the bodies' surface triangles. Both scenes have one material
# id (0) for all bodies, so the material column replaces every body's model.
# Their ends: the balls have parted (t = 0.15 s), the stack is at rest
# (t = 1 s).
CASES.update({
    "contact_two_balls": {"dir": "parameters",
                          "scene": "contact_two_balls.prm",
                          "kind": "contact_balls",
                          "sets": ["Time/Minimum time step=7.5e-5"]},
    "contact_block_stack": {"dir": "parameters",
                            "scene": "contact_block_stack.prm",
                            "kind": "contact_stack",
                            "sets": ["Time/Minimum time step=1.5e-4"]},
})
# The other shipped scenes of issue 24, at the sizes of their ctests (the
# twisted scenes coarsened, tests/scenes/CMakeLists.txt), with the scenes'
# own material (neo_hookean) only: the question is each backend's
# iterations and dt halvings.
TWIST_MAT = ("Mesh/Generator arguments=10, 10, 2 : -0.5, -0.5, -0.01 : "
             "0.5, 0.5, 0.01 : true")
TWIST_ROD = ("Mesh/Generator arguments=25, 2, 2 : 0, -0.01, -0.01 : "
             "1, 0.01, 0.01 : true")
for name, sets in (("stiff_ball", []), ("friction_ramp", []),
                   ("mat_twist", [TWIST_MAT]),
                   ("rod_twist", [TWIST_ROD, "Time/Time step=0.02",
                                  "Time/End time=5"])):
    CASES["contact_" + name] = {
        "dir": "parameters", "scene": "contact_%s.prm" % name,
        "kind": "contact_bodies", "materials": ["neo_hookean"],
        "timeout": 400, "sets": sets}
STACK_WEIGHT = 31.7844   # N: (m1 + m2 + m3) g of contact_block_stack.prm
INVERTED_START = ("inversion_mirror", "inversion_flat", "inversion_point",
                  "random_start")

CRITERIA = {
    "recover": "exit 0, every step converged, W_end <= 1e-2 W_0, "
               "0.5 < min J (last step) < 1.5; neo_hookean on an inverted "
               "or flat start: exit 1 with 'the initial guess is infeasible'",
    "bounded": "exit 0, every step converged without retries, total "
               "energy <= E_0 + 1e-8 max|energy term| at every step",
    "static": "exit 0, converged; tip deflection reported (Q2 nu 0.45: "
              "13.78 mm with newton)",
    "prescribed": "exit 0, every load step converged, min J > 0 throughout, "
                  "final elastic energy not above newton's (relative 1e-6): "
                  "a quasi-static load path must end in the same minimum",
    "contrast": "exit 0, every step converged, tip u_z within 1e-6 m of "
                "newton + klu (-0.0589163141 m for stable_neo_hookean)",
    "contact": "exit 0, every step converged, min_distance > 0 at every step "
               "(no penetration), contact_force at the end within 1% of newton's "
               "with the same material (for the impact, at rest at t = 1 s, "
               "newton's is the weight to 1e-5)",
    "contact_balls": "exit 0, every step converged, the balls come within "
                     "d_hat (some min_distance >= 0) and min_distance > 0 "
                     "at every step in contact (statistics.csv: -1 = no "
                     "pair within d_hat), total momentum_x equal to the "
                     "initial m v (3.0792 kg m/s) to 1e-6 at every step, "
                     "and both probes' end displacements within 1% (of "
                     "their norm) of newton's with the same material",
    "contact_bodies": "exit 0, every step converged, the surfaces come "
                      "within d_hat (some min_distance >= 0) and "
                      "min_distance > 0 at every step in contact; the "
                      "scenes' own material only",
    "contact_stack": "exit 0, every step converged, min_distance > 0 at "
                     "every step (floor and between the blocks), and the "
                     "floor's force at t = 1 s (body_forces.csv, obstacle_fz "
                     "summed over the blocks) within 1%% of the total weight "
                     "%.4f N (newton: 31.7843999659 N)" % STACK_WEIGHT,
}
KLU_TIP = {"stable_neo_hookean": -0.0589163141}


def energy_rises(stats, relative=1e-8):
    """The rises of total_energy above relative * the largest energy term,
    and that term."""
    scale = vt.energy_scale(stats, vt.ENERGY_TERMS + ("barrier_energy",))
    return vt.energy_rises(stats, relative * scale), scale


REFERENCE_W = {}   # (case, material) -> final W of newton, set by write()
REFERENCE_F = {}   # (case, material) -> final contact force of newton
REFERENCE_P = {}   # (case, material) -> newton's probes at the end


def end_probes(r):
    """[(ux, uy, uz) of each probe] at the last written step, or None."""
    rows = r.get("probes_end")
    if not rows:
        return None
    return [(p["ux"], p["uy"], p["uz"]) for p in
            sorted(rows, key=lambda p: p["probe"])]


def judge(r):
    """(passed, short reason) for one run."""
    case, kind = r["case"], CASES[r["case"]]["kind"]
    stats, rc = r["stats"], r["returncode"]
    if (kind == "recover" and r["material"] == "neo_hookean" and
            case in INVERTED_START):
        ok = rc == 1 and "initial guess is infeasible" in r["error"]
        return ok, "refused" if ok else "not refused: rc %s %s" % (
            rc, r["error"])
    if rc != 0:
        return False, "exit %s" % rc
    steps = stats[1:]
    if any(s["converged"] != 1 for s in steps):
        return False, "unconverged step"
    if kind == "recover":
        W0, W1 = stats[0]["elastic_energy"], stats[-1]["elastic_energy"]
        if not W1 <= 1e-2 * W0:
            return False, "W_end/W_0 = %.2g" % (W1 / W0)
        if not 0.5 < stats[-1]["min_J"] < 1.5:
            return False, "min J end %.3g" % stats[-1]["min_J"]
        return True, "W_end/W_0 %.1e" % (W1 / W0)
    if kind == "bounded":
        retries = sum(s["retries"] for s in steps)
        rises, scale = energy_rises(stats)
        E0 = stats[0]["total_energy"]
        if any(s["total_energy"] > E0 + 1e-8 * scale for s in stats):
            return False, "energy above E_0"
        if retries:
            return False, "%d retries" % retries
        return True, "%d rises" % len(rises)
    if kind == "static":
        return True, "tip %.2f mm" % (-1e3 * r["probe"]["uz"])
    if kind == "prescribed":
        if min(s["min_J"] for s in stats) <= 0:
            return False, "min J <= 0"
        ref = REFERENCE_W.get((case, r["material"]))
        W = stats[-1]["elastic_energy"]
        if ref is not None and W > ref * (1 + 1e-6):
            return False, "W_end %.6g > newton's %.6g: another critical " \
                "point" % (W, ref)
        return True, "min J %.2f" % min(s["min_J"] for s in stats)
    if kind == "contrast":
        lin = sum(s["linear_iterations"] for s in steps)
        ref = KLU_TIP.get(r["material"])
        if ref is not None and abs(r["probe"]["uz"] - ref) > 1e-6:
            return False, "tip %.9g vs klu %.9g" % (r["probe"]["uz"], ref)
        return True, "%d lin. it." % lin
    if kind == "contact":
        d = min(s["min_distance"] for s in stats)
        if not d > 0:
            return False, "min distance %.3g: penetration" % d
        F = stats[-1]["contact_force"]
        ref = REFERENCE_F.get((case, r["material"]))
        if ref is not None and abs(F - ref) > 1e-2 * abs(ref):
            return False, "F_end %.4g vs newton's %.4g" % (F, ref)
        return True, "min d %.2g, F %.4g" % (d, F)
    if kind in ("contact_balls", "contact_stack", "contact_bodies"):
        touching = [s["min_distance"] for s in stats
                    if s["min_distance"] >= 0]
        if not touching:
            return False, "no contact"
        d = min(touching)
        if kind == "contact_stack":
            d = min(s["min_distance"] for s in stats)
        if not d > 0:
            return False, "min distance %.3g: penetration" % d
    if kind == "contact_balls":
        p0 = stats[0]["momentum_x"]
        dp = max(abs(s["momentum_x"] - p0) for s in stats)
        if dp > 1e-6 * abs(p0):
            return False, "momentum_x drifts by %.2g" % dp
        P, ref = end_probes(r), REFERENCE_P.get((case, r["material"]))
        if P is None:
            return False, "no probes"
        if ref is not None:
            err = math.sqrt(sum((a - b) ** 2 for p, q in zip(P, ref)
                                for a, b in zip(p, q)))
            size = math.sqrt(sum(b * b for q in ref for b in q))
            if err > 1e-2 * size:
                return False, "probes %.3g m from newton's (%.2g%%)" % (
                    err, 100 * err / size)
        return True, "min d %.2g, u_x %.4g / %.4g" % (d, P[0][0], P[1][0])
    if kind == "contact_bodies":
        return True, "min d %.2g" % d
    if kind == "contact_stack":
        F = r.get("floor_force")
        if F is None:
            return False, "no body_forces.csv"
        if abs(F - STACK_WEIGHT) > 1e-2 * STACK_WEIGHT:
            return False, "floor %.5g N vs weight %.4f N" % (F, STACK_WEIGHT)
        return True, "min d %.2g, floor %.6g N" % (d, F)
    return False, "unknown case kind"


def certified(r):
    """(certified minima, saddles, accepted steps) of a run; None where
    the run has no certificate columns."""
    steps = r["stats"][1:]
    if not steps or "negative_eigenvalues" not in steps[0]:
        return None
    n = [int(s["negative_eigenvalues"]) for s in steps]
    return sum(1 for k in n if k == 0), sum(1 for k in n if k > 0), len(n)


def cell(r):
    ok, why = judge(r)
    steps = r["stats"][1:]
    it = sum(int(s["newton_iterations"]) for s in steps)
    halvings = sum(int(s["retries"]) for s in steps)
    # a failed run's statistics stop before the failed step: use the
    # process time (includes start-up, ~2 s) for it
    wall = (r["stats"][-1]["wall_seconds"] if r["stats"] and
            r["returncode"] == 0 else r["elapsed"])
    c = certified(r)
    minima = "" if c is None else "<br>minima %d/%d" % (c[0], c[2])
    return "%s<br>%d it, %d halv., %.1f s<br>%s%s" % (
        "pass" if ok else "**FAIL**", it, halvings, wall, why, minima)


def certified_table(results):
    """Markdown lines: per backend, the accepted steps that were certified
    minima, and the runs with saddles."""
    L = ["| backend | accepted steps | certified minima | saddles "
         "(flagged) | undecided | runs with a saddle |", "|---|---|---|---|---|---|"]
    for b in BACKENDS:
        runs = [r for r in results if r["backend"] == b and certified(r)]
        total = [certified(r) for r in runs]
        n = sum(c[2] for c in total)
        minima = sum(c[0] for c in total)
        saddles = sum(c[1] for c in total)
        which = ["%s / %s (%d of %d)" % (r["case"], r["material"],
                                         certified(r)[1], certified(r)[2])
                 for r in runs if certified(r)[1]]
        L.append("| %s | %d | %d (%.1f%%) | %d | %d | %s |" % (
            b, n, minima, 100.0 * minima / max(n, 1), saddles,
            n - minima - saddles, "; ".join(which) or "none"))
    return L


# Why each failure happened, written after reading the failure reports and
# iteration logs of the run in matrix.json (key: case, backend, material;
# None matches any).
FC_KINK = ("fixed_corotated's energy mu |F - R|^2 has a gradient "
           "2 mu (F - R) + ... that jumps where sigma_i + sigma_j = 0 (R = U V^T "
           "flips there; doc/materials.md: the tangent is singular there). The "
           "exact mirror (sigma = 1, 1, -1) and the collapsed point (F ~ 0, "
           "every sigma ~ 0) start *on* that kink, so no small-gradient point "
           "exists next to x_n: halving dt cannot help (the inertia term only "
           "pins the minimizer closer to the kink). Newton's projected "
           "direction clamps the twist eigenvalue 2 mu (1 - 2/(sigma_i + "
           "sigma_j)) -> -inf to 0 and creeps (|g| 70 -> 63 over the last "
           "iterations at dt = 1.6e-4); KINSOL stalls the same way. Not a "
           "code bug: a limitation of the model at exactly degenerate "
           "inverted states (flat and random starts, with sigma_i + sigma_j "
           "!= 0, recover).")
FP_STOP = ("KINSOL fixed_point stops by its own test, derived from the "
           "common test through the first step's ratio |H0^-1 g0| / |g0| "
           "(doc/solvers.md: 'so that KINSOL's test implies ours'), but here "
           "it does not imply it: the iteration log shows attempts ending "
           "after ~10 iterations at |g| = 6.2e-5, 1.8e-5, 1.6e-5 against a "
           "target of 1.5e-5 (huge_dt_1, step 1), so the common measure "
           "rejects the step and the integrator halves dt although a few more "
           "iterations would have converged. Reported as a bug.")
EXPLANATIONS = [
    (("inversion_mirror", None, "fixed_corotated"), FC_KINK),
    (("inversion_point", None, "fixed_corotated"), FC_KINK),
    (("huge_dt_0.05", "newton", None),
     "Newton stalls near the static sag: the quadrature-point projected "
     "tangent clamps the slightly negative twist/geometric-stiffness "
     "eigenvalues of the prestressed bar, so its direction is not the Newton "
     "direction; the predicted decrease (~1e-12 J) is far below the "
     "round-off of E (energy_noise 2e-7 J in the iteration log), Armijo "
     "cannot be verified, the step shrinks to 2.9e-11 and |g| stays at "
     "2.1e-5 N for 100 iterations (> 1e-6). The round-off-band rule "
     "(accept a full step that halves |g|) does not fire because the "
     "projected step does not halve |g|. The same run with Hessian "
     "projection = none or element needs 1 iteration per step and no "
     "retries. Reported as a bug (line search / projection near rest)."),
    (("huge_dt_0.2", "newton", "neo_hookean"),
     "Same stall as huge_dt_0.05 / newton (numerical quadrature-point "
     "projection of neo_hookean near rest)."),
    (("huge_dt_0.05", "kinsol-fp-aa", None), FP_STOP),
    (("huge_dt_0.2", "kinsol-fp-aa", None), FP_STOP),
    (("huge_dt_1", "kinsol-fp-aa", None), FP_STOP),
    (("contrast_cg_amg", "kinsol-fp-aa", None),
     "Every step converged, but two steps were retried with dt/2 (the "
     "fixed_point stopping mismatch, see huge_dt_1 / kinsol-fp-aa), so the "
     "run integrates a different dt sequence and its tip at t = 0.1 differs "
     "by 1% from the uniform-dt klu reference: a time-discretization "
     "difference, caused by the spurious retries."),
    (("contrast_gmres_ilu", "kinsol-fp-aa", None),
     "As contrast_cg_amg / kinsol-fp-aa: spurious retries change the dt "
     "sequence."),
    (("incompressible_q2_nu0.49", "kinsol-fp-aa", "neo_hookean"),
     "Anderson-accelerated chord iteration on lambda/mu = 50: converges "
     "linearly and slowly (|g| 6e-4 after 24 iterations), then the "
     "stopping mismatch (FP_STOP) ends it; quasi-static, so no retry."),
    (("incompressible_q2_nu0.49", "kinsol-fp-aa", None),
     "KINSOL fixed_point reached |g| = 9e-6 (stable_neo_hookean) / 8e-6 "
     "against the target 6.8e-6 (1e-6 |g_0|) and stopped by its own test: "
     "the stopping mismatch described under huge_dt_1 / kinsol-fp-aa. "
     "Quasi-static with constant load, so no retry."),
    (("incompressible_q1_nu0.499", "kinsol-fp-aa", None),
     "The chord iteration u <- u - H(u0)^-1 g(u) on a Q1 mesh at "
     "lambda/mu = 500 (volumetric locking: the tangent is dominated by the "
     "penalty-like lambda term) contracts slowly; KINSOL stopped after 12 "
     "iterations at |g| = 6.5e-4 (target 1.2e-5)."),
    (("incompressible_q2_nu0.499", "kinsol-fp-aa", None),
     "The Anderson-accelerated chord iteration diverges at lambda/mu = 500: "
     "extrapolated iterates invert elements (40+ evaluations at infeasible "
     "states refused, |g| -> inf or 1e47). One Hessian per step is not "
     "enough where H changes by O(lambda) within the step."),
    (("extreme_stretch", "kinsol-fp-aa", None),
     "Converged by the common measure at every step, but from t = 0.05 on "
     "to a different equilibrium than newton: final W 31956 vs 31005 J "
     "(stable_neo_hookean), 37579 vs 36854 J (fixed_corotated); neo_hookean "
     "agrees to 12 digits. grad E = 0 is all a fixed-point iteration sees: "
     "the Anderson-accelerated chord iteration lands on a critical point "
     "of higher energy (a saddle or a worse local minimum of the stretched "
     "bar), which no energy test rejects. A wrong answer that converges."),
    (("extreme_stretch", "kinsol-ls", None),
     "KINSOL's line search works on the merit 1/2 |D_F grad E|^2 and "
     "assumes the exact Jacobian: -J^-1 F is then a descent direction for "
     "it. With the quadrature-point *projected* Hessian (the tangent of the "
     "stretched bar has clamped negative eigenvalues in the laterally "
     "compressed directions) -J_p^-1 F need not be one, the line search "
     "fails after 3 iterations and the step is rejected at every dt. The "
     "same scene with Hessian projection = none passes with kinsol-ls."),
]
CONTACT_KINSOL_FIRST = (
    "KINSOL gets no step bound from the contact term (Newton's line search "
    "caps every trial at 0.9 of the nodes' time of impact, doc/contact.md): "
    "at dt = 0.1 s the predictor carries the disc 1 m, through the floor, so "
    "the step starts from x_n and the Newton step towards free fall "
    "penetrates; every penetrating trial is refused as a recoverable error, "
    "KINSOL shortens it a few times and gives up ('Unable to correct "
    "repeated recoverable system function errors') after 2 to 6 "
    "iterations, and dt is halved. Only steps much shorter than the flight "
    "to the floor succeed near it: step 3 (the disc 5.6 mm above the floor "
    "at 10 m/s) was accepted at dt = 7.8e-4 s in the run with the scene's "
    "own minimum (1e-6 s), where kinsol-ls completes the scene with 15 "
    "retries (bench/contact/run.py, doc/contact.md); the matrix's minimum "
    "1.5e-3 s stops it there.")
EXPLANATIONS += [
    (("contact_impact", "kinsol-ls", None), CONTACT_KINSOL_FIRST),
    (("contact_impact", "kinsol-fp-aa", None),
     "The same first steps as kinsol-ls (refused penetrating trials, dt "
     "halved to 1.6e-3 s by step 3), and fixed_point has no line search at "
     "all: u <- u - H0^-1 g(u) with the Hessian of the step's start (the "
     "nodes beyond d_hat, so no barrier stiffness in it) and Anderson's "
     "extrapolation jump through the floor and end at |g| = inf. The report "
     "names both causes of infeasibility ('J <= 0, or a node inside an "
     "obstacle'); stable_neo_hookean and fixed_corotated are defined at "
     "J <= 0, so here the last state is a penetrating one."),
    (("contact_ball_drop_0.3", "kinsol-fp-aa", None),
     "Every step converged and no node penetrated (min distance 2.8e-5 m), "
     "but 24 to 28 attempts failed during the two landings (50 iterations "
     "ending at |g| = inf, a penetrating last state, or at |g| = 75 to "
     "1600): the chord Hessian H0 of the step's start lacks most of the "
     "barrier's stiffness kappa b''(d), which grows like 1/d as the ball "
     "sinks into the barrier, so the fixed-point map overshoots into the "
     "floor. The retries change the dt sequence (93 to 96 steps against "
     "75), and t = 0.3 s falls in the second landing, where the force "
     "swings by tens of N per step: a different discretization, compared "
     "at a different phase of the bounce, as in contrast_cg_amg / "
     "kinsol-fp-aa."),
]
# Contact between bodies (contact_two_balls, contact_block_stack).
SURFACE_GUARD = (
    "The retry's 'initial guess is infeasible' is wrong, and it ends the "
    "run: the retried step starts from x_n, which is feasible (and "
    "stable_neo_hookean / fixed_corotated are defined at J <= 0, so the "
    "'J <= 0' of the message cannot be the cause). For every backend but "
    "newton, src/experiment/simulation.cc calls "
    "SurfaceContactTerm::guard_evaluations(u0) once, at t = 0, and an "
    "evaluation is refused when the straight path from the last safe "
    "evaluated state (safe_positions) to it crosses a surface "
    "(reached_without_crossing); nothing resets safe_positions to x_n "
    "when an attempt fails, so the retry's first evaluation is judged "
    "from the failed attempt's last safe iterate, its x_n is refused, and "
    "the rule 'an infeasible start is not retried' (finding 5) stops the "
    "run far above the minimum time step. Fixed after this run: "
    "SurfaceContactTerm::begin_step makes x_n the safe state of every "
    "attempt; with it kinsol-fp-aa runs the two balls (as shipped, "
    "neo_hookean) "
    "to the end (steps 15-18 retried at dt/4 to dt/32, exit 0); these "
    "entries are the run before the fix.")
EXPLANATIONS += [
    (("contact_two_balls", "kinsol-fp-aa", "fixed_corotated"),
     "Step 15 (the first step in which the balls come within d_hat) was "
     "still running when the matrix's 60 s limit stopped the run; the "
     "iteration log ends with step 14 (steps 1 to 14, free flight, "
     "converge at the predictor). stable_neo_hookean fails in this step "
     "and neo_hookean in step 18 (see them)."),
    (("contact_two_balls", "kinsol-fp-aa", "stable_neo_hookean"),
     "Step 15, the first in contact: the chord iteration u <- u - H0^-1 "
     "g(u) uses the Hessian of the step's start, where the balls are "
     "beyond d_hat, so it has none of the barrier's stiffness, and it "
     "diverges (|g| 30 -> 5e12 -> 1.4e44 N in iterations 1 to 3, inf "
     "after 12, with 8 evaluations at infeasible states refused; the "
     "same cause as "
     "contact_ball_drop_0.3 / kinsol-fp-aa). " + SURFACE_GUARD),
    (("contact_two_balls", "kinsol-fp-aa", "neo_hookean"),
     "Steps 15 to 17, the first in contact, each fail twice (the chord "
     "Hessian of the step's start has no barrier stiffness: |g| = 1.7e5 "
     "to 2e17 at the end of the attempts) and pass at dt/4; step 18 "
     "fails once (26 iterations, |g| = 269), and then " +
     SURFACE_GUARD[0].lower() + SURFACE_GUARD[1:]),
    (("contact_block_stack", "kinsol-fp-aa", None),
     "Step 1 (neo_hookean: step 2, after step 1 passed at dt/2), the "
     "blocks' landing: the chord iteration u <- u - H0^-1 g(u) uses the "
     "Hessian of the step's start, where the gaps (1 mm) are beyond d_hat "
     "(at rest the stack sits at gaps of 0.34 mm), so it has none of the "
     "barrier's stiffness; with Anderson's extrapolation |g| jumps from "
     "4.6 to 1.5e5 N in the first iteration and the attempt ends at "
     "|g| = inf after 21 to 50 iterations, 15 to 27 evaluations at "
     "infeasible states refused (as contact_ball_drop_0.3 / "
     "kinsol-fp-aa). " +
     SURFACE_GUARD),
    (("contact_block_stack", "kinsol-ls", None),
     "Not contact: the round-off floor of finding 3. From step 6 on the "
     "stack is nearly at rest (|g_0| = 0.031 N at the step's start), the "
     "target Tolerance |g_0| = 1e-8 x 0.031 = 3.1e-10 N (the scene's "
     "Absolute tolerance is the default 1e-10) is at the gradient's "
     "round-off for E = 1e8 blocks, and KINSOL's iterations end at |g| = "
     "3.3e-10 to 4.5e-10 N in all 8 attempts (halving dt lowers |g_0| and "
     "the target with it: 1.1e-10 N in the last). The report prints |g| "
     "with 6 decimals, hence '|g| = 0.000000 above the tolerance' "
     "(finding 15). Newton reaches the target in 5 iterations per step."),
]
KINSOL_LS_INCOMPRESSIBLE = (
    "KINSOL linesearch stagnates: the first full Newton step from the "
    "undeformed bar raises |g| from 6.8 to 1.0e4 (lambda/mu = 50 to 500 "
    "makes grad E strongly nonlinear along the step), KINSOL's line search "
    "on the residual merit then accepts ever shorter steps, |g| sits at 6.3 "
    "to 11 for 100 iterations and E even rises (-0.0690 -> -0.0679 J in the "
    "iteration log): the merit function is the residual, not E. Not the "
    "projection: Hessian projection = none fails the same way (|g| = 6.32). "
    "vbe's Newton with the energy line search solves the same problem in 4 "
    "to 11 iterations.")

# ROL (rol-tr, rol-ls). These entries go in front, so that they, and not
# the newton-worded ones with backend None, explain the ROL cells.
ROL_KINK = (
    "The fixed_corotated kink explained under %s / newton / "
    "fixed_corotated above: ROL takes Newton's iterates. rol-tr's "
    "truncated CG, preconditioned by klu (an exact inverse of the "
    "projected Hessian), stops after 1 iteration at the projected Newton "
    "step (2 linear iterations per iteration in the log: one Hessian "
    "product, one klu solve); the first trial of each attempt is "
    "unbounded (`ROL/Initial radius` = 0), and with `ROL/Output level = "
    "1` all %d trust-region iterations of the 7 attempts are accepted "
    "(tr_flag 0), none of the CG solves ends at the radius and delta "
    "stays inf (with the 0.01 body sizes of build 68a53ab the radius cut "
    "the first Newton steps of the first attempts; on the passing "
    "inverted starts that cost 1 to 2 iterations, inversion_mirror / "
    "stable_neo_hookean 250, now newton's 248); rol-ls's line search "
    "accepts "
    "alpha = 1 at every iteration (step_length 1 in all rows of the "
    "iteration log). Both end at newton's |g|, %s N (target %s N = 1e-6 "
    "|g_0|), still falling only linearly (%s over the last 10 "
    "iterations, steps of %s m). Neither globalization can help: the "
    "full steps are accepted, and it is the projected direction that "
    "creeps.")
CONTACT_IMPACT_ROL_NEO = (
    "Not a solver failure: the reference moves. Every step converged and "
    "nothing penetrated; the criterion compares the force at t = 1 s with "
    "newton's, and newton / neo_hookean is not at rest then: it stays "
    "balanced on the bottom vertex (the saddle of finding 11) until t = "
    "0.85 s, tips off in the step to t = 0.95 s and at t = 1 s is still "
    "rolling (kinetic energy 0.12 J, E = -30.81 J, F = 303.43 N, 1%% above "
    "the weight). %s So the force differs from newton's by %s N = %s, "
    "over the 1%% limit; %s")
EXPLANATIONS[:0] = [
    (("inversion_mirror", b, "fixed_corotated"),
     ROL_KINK % ("inversion_mirror", 700, "62.998088",
                 "0.135", "113.7 -> 63.0", "1.5e-7"))
    for b in ("rol-tr", "rol-ls")] + [
    (("inversion_point", b, "fixed_corotated"),
     ROL_KINK % ("inversion_point", 700, "2.092699",
                 "0.072", "3.66 -> 2.09", "5e-8"))
    for b in ("rol-tr", "rol-ls")] + [
    (("contact_impact", "rol-ls", "neo_hookean"),
     CONTACT_IMPACT_ROL_NEO % (
         "rol-ls's first step took dt = 0.1 s at once (34 iterations; "
         "newton's was retried at 0.05 s), so its dt sequence and its path "
         "differ: the disc tips off in the step to t = 0.45 s and is at "
         "rest on a facet at t = 1 s (kinetic energy 1.4e-4 J, E = -30.936 "
         "J, the -30.94 J of finding 11's rest on a facet, F = 300.30 N, "
         "the weight 300.33 N to 1e-4).", "3.1", "1.03%",
         "against the weight (newton / stable_neo_hookean's force at "
         "rest, 300.33 N) it would pass. Unchanged by the final build "
         "(the same iterates: a line search has no radius).")),
    (("contact_impact", "rol-tr", "neo_hookean"),
     CONTACT_IMPACT_ROL_NEO % (
         "rol-tr's first step is retried three times (dt = 0.1, 0.05, "
         "0.025 s: 'no convergence in 50 iterations', with 13, 14 and 11 "
         "trial points through the floor refused, f = +inf) and accepted "
         "at 0.0125 s (42 iterations, 9 refused). The unbounded first "
         "trial (`ROL/Initial radius` = 0) does not help: with `ROL/Output "
         "level = 1` the full step (snorm 0.495 in ROL's norm at dt = 0.1 "
         "s) and the next at 1/4 of it both reach the floor, the radius is "
         "then 7.7e-3 and saw-tooths down, times 2.5 at each accepted "
         "boundary step and 1/16 of the trial (ROL's shrinking rate for a "
         "negative rho) at each refused one, so by 2.5^2/16 = 0.39 per "
         "cycle, to 2.7e-5 at iteration 25; 47 of the 50 CG solves end at "
         "the radius, only iterations 49 and 50 are interior, and the "
         "attempt ends at |g| = 16.9 N (|g_0| = 374 N, target 1e-9 |g_0|). "
         "At dt = 0.025 s it gets further (|g| = 1.4e-4 N after 50, "
         "falling 3.4x per iteration, target 1.4e-6 N). The same first "
         "step as with build 68a53ab's 0.01 body sizes (3 retries, 42 to "
         "45 iterations); ROL's Cauchy-point estimate (the first build) "
         "had converged at dt = 0.1 s in 46 with 8 refused trials. Its dt "
         "sequence differs from newton's, and so does the phase of the "
         "tipping: balanced on the bottom vertex until t = 0.7375 s (from "
         "step 6 on each step fails at dt = 0.1 s and is retried at 0.05 "
         "s, as newton's), tipped off in the step to t = 0.8375 s (50 "
         "iterations at dt = 0.1 s), and at t = 1 s still rolling too "
         "(kinetic energy 0.018 J, E = -30.885 J, F = 298.65 N).", "4.8",
         "1.6%",
         "two runs caught at different moments of the same roll-off, not a "
         "wrong answer (against the weight, 300.33 N, it is 0.6%).")),
]

# The contact scenes of issue 24 (the scenes' own material only).
ROD_PROJECTED = (
    "The quadrature-point projection on the twisted rod. With the exact "
    "Hessian (the scene as shipped, its ctest's size) Newton runs it in "
    "1210 iterations with 4 dt halvings in 33 s; with the projection the "
    "matrix's runs fail every step from t = 0.91 s on at dt = 0.02 s "
    "(50 iterations without convergence) and pass at dt/2 in 26 to 33, "
    "so they reach t = 4.4 s (newton: 18657 iterations, 446 halvings) "
    "when the 400 s limit stops them. From t = 0.9 s the rod is bent, "
    "compressed and twisted: the geometric stiffness of its torsion and "
    "compression is negative at the quadrature points, the projection "
    "clamps it, and the projected Newton model is poor along the coiling "
    "mode, as on the squeezed bar (finding 12). KINSOL passes here (its "
    "matrix is the same projection, but its line search accepts what "
    "the energy's Armijo test refuses).")
EXPLANATIONS += [
    (("contact_rod_twist", "newton", None), ROD_PROJECTED),
    (("contact_rod_twist", "rol-tr", None), ROD_PROJECTED),
    (("contact_rod_twist", "rol-ls", None), ROD_PROJECTED),
    (("contact_stiff_ball", "kinsol-ls", None),
     "The round-off floor of finding 3: from step 17 the ball rests on the "
     "plate, the target 1e-8 |g_0| = 1.6e-10 N (|g_0| = 0.016 N) lies at "
     "the gradient's round-off with the 1e3 stiffness contrast, and every "
     "attempt's iterations end at |g| = 2.0e-10 to 2.2e-10 N, down to the "
     "minimum time step. Newton's iterates land below the floor here "
     "(476 iterations, no halving)."),
    (("contact_stiff_ball", "kinsol-fp-aa", None),
     "Step 66, the ball at rest: the chord iteration with Anderson "
     "acceleration stalls at |g| = 1.27e-8 to 3.76e-8 N in every attempt "
     "(2 to 3 iterations, then no decrease), far above the target "
     "1e-8 |g_0| = 3.2e-11 N; the chord matrix, the Hessian of the step's "
     "start, no longer contracts the barrier's stiff residual."),
    (("contact_friction_ramp", "kinsol-fp-aa", None),
     "Step 1, the block's landing on the ramp: the chord iteration uses "
     "the Hessian of the step's start, where the block is beyond d_hat, "
     "so it has none of the barrier's stiffness; |g| falls only from "
     "48483 to 4 N in 20 iterations and the attempts end unconverged down "
     "to the minimum time step (as contact_block_stack / kinsol-fp-aa)."),
]


def explanation(r):
    if r["case"].startswith("incompressible") and r["backend"] == "kinsol-ls":
        return KINSOL_LS_INCOMPRESSIBLE
    for (case, backend, material), text in EXPLANATIONS:
        if text and ((case is None or case == r["case"]) and
                     (backend is None or backend == r["backend"]) and
                     (material is None or material == r["material"])):
            return text
    return "(not analysed yet: see the failure report above)"


def plot(results, directory):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return None
    cases = list(CASES)
    cols = 4
    # at least two empty panels at the end, for the legend
    rows = int(math.ceil((len(cases) + 2) / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 3.0 * rows))
    styles = {"newton": "-", "kinsol-ls": "--", "kinsol-fp-aa": ":",
              "rol-tr": "-.", "rol-ls": (0, (5, 1, 1, 1, 1, 1))}
    colors = {"stable_neo_hookean": "C0", "fixed_corotated": "C1",
              "neo_hookean": "C2"}
    for ax, case in zip(axes.flat, cases):
        for r in results:
            if r["case"] != case or len(r["stats"]) < 2:
                continue
            t = [s["time"] for s in r["stats"]]
            E = [s["total_energy"] for s in r["stats"]]
            ax.plot(t, E, linestyle=styles[r["backend"]],
                    color=colors[r["material"]],
                    label="%s %s" % (r["backend"], r["material"]))
        ax.set_title(case, fontsize=9)
        ax.set_xlabel("t [s]", fontsize=8)
        ax.set_ylabel("total energy [J]", fontsize=8)
        ax.tick_params(labelsize=7)
        if CASES[case]["kind"] == "recover":
            ax.set_yscale("symlog", linthresh=1e-2)
    for ax in list(axes.flat)[len(cases):]:
        ax.axis("off")
    handles, labels = [], []
    for ax in axes.flat:
        for h, l in zip(*ax.get_legend_handles_labels()):
            if l not in labels:
                handles.append(h)
                labels.append(l)
    fig.legend(handles, labels, loc="lower right", fontsize=8, ncol=2)
    fig.tight_layout()
    path = os.path.join(directory, "energy.png")
    fig.savefig(path, dpi=80)
    plt.close(fig)
    return path


def write(results, root, directory, vbe):
    by = {(r["case"], r["backend"], r["material"]): r for r in results}
    for r in results:
        if (r["backend"] == "newton" and r["returncode"] == 0 and r["stats"]
                and CASES[r["case"]]["kind"] == "prescribed"):
            REFERENCE_W[r["case"], r["material"]] = \
                r["stats"][-1]["elastic_energy"]
        if (r["backend"] == "newton" and r["returncode"] == 0 and r["stats"]
                and CASES[r["case"]]["kind"] == "contact"):
            REFERENCE_F[r["case"], r["material"]] = \
                r["stats"][-1]["contact_force"]
        if (r["backend"] == "newton" and r["returncode"] == 0 and r["stats"]
                and CASES[r["case"]]["kind"] == "contact_balls"
                and end_probes(r)):
            REFERENCE_P[r["case"], r["material"]] = end_probes(r)
    cols = [(b, m) for b in BACKENDS for m in MATERIALS]
    png = plot(results, directory)
    L = []
    L.append("# Robustness matrix: hard cases\n")
    L.append("Generated by `bench/hard_cases` (the scenes are in "
             "`parameters/hard/`, each documented in its header; the "
             "reference configuration of each case is a ctest with label "
             "`hard`, `tests/hard/`; the contact cases run the shipped "
             "`parameters/contact_*.prm`, doc/contact.md). Every backend uses "
             "`Hessian projection = quadrature_point` (analytic eigensystem "
             "for stable_neo_hookean and fixed_corotated, numerical for "
             "neo_hookean), `relative_gradient` with Tolerance 1e-6. "
             "kinsol-ls: KINSOL linesearch; kinsol-fp-aa: KINSOL "
             "fixed_point with Anderson subspace size 5; rol-tr: Trilinos "
             "ROL's trust region with the truncated CG subproblem "
             "(preconditioned by the Linear solver section; `Initial "
             "radius` = 0: every time step's first trial is unbounded, the "
             "subproblem's full step); "
             "rol-ls: ROL's line search with "
             "the newton_krylov direction and roundoff_backtracking "
             "(the ROL defaults of `Nonlinear solver / ROL`). The matrix "
             "lowers "
             "`Minimum time step` so that at most about 6 halvings are tried"
             " per failed step, and stops a run after %d s (the contact "
             "scenes of issue 24: 400 s).\n" % 60)
    L.append("Cell: pass/FAIL, Newton (or KINSOL, or ROL) iterations summed "
             "over the accepted steps (a run that fails in its first step "
             "shows 0), dt halvings (retries), the run's wall time from "
             "statistics.csv, the deciding measurement, and the accepted "
             "steps certified minima (below). Wall times are those of a shared "
             "2-core machine: the rol-tr and rol-ls columns ran one at a "
             "time while other sessions built and ran vbe (load average 4 "
             "to 5), the other columns two at a time (finding 10); they "
             "compare only "
             "roughly.\n")
    L.append("## Pass criteria\n")
    for k, v in CRITERIA.items():
        cs = ", ".join(c for c in CASES if CASES[c]["kind"] == k)
        L.append("- **%s** (%s): %s." % (k, cs, v))
    L.append("")
    L.append("## Matrix\n")
    L.append("| case | " + " | ".join("%s<br>%s" % (b, m) for b, m in cols)
             + " |")
    L.append("|---" * (len(cols) + 1) + "|")
    for case in CASES:
        row = [case]
        for b, m in cols:
            r = by.get((case, b, m))
            row.append(cell(r) if r else "—")
        L.append("| " + " | ".join(row) + " |")
    L.append("")
    n = len(results)
    npass = sum(1 for r in results if judge(r)[0])
    L.append("**%d of %d runs pass.**\n" % (npass, n))
    L.append("## Certified minima per backend\n")
    L.append("Every run certifies each accepted step as a diagnosis that "
             "does not change it (`Minimum certificate`: Check = final, "
             "Method = inertia, Escape budget = 0: MUMPS' count of "
             "negative eigenvalues of the exact Hessian, doc/stability.md). "
             "Undecided: a step whose certificate failed (none expected).\n")
    L.extend(certified_table(results))
    L.append("")
    old_png = os.path.join(directory, "energy.png")
    if png or os.path.exists(old_png):
        L.append("![total energy per step](results/robustness/energy.png)\n")
        L.append("Total energy per step (line style: backend, colour: "
                 "material; recovery cases on a symlog axis)%s.\n" % (
                     "" if png else "; not redrawn by the last run of the "
                     "script (no matplotlib there): the cases added since "
                     "may be missing from it"))
    L.append("## Measured per case (reference: newton, stable_neo_hookean)\n")
    L.append("| case | steps | retries | min J (run) | energy rises | "
             "max rise / scale | wall s |")
    L.append("|---|---|---|---|---|---|---|")
    for case in CASES:
        r = by.get((case, "newton", "stable_neo_hookean"))
        if not r or not r["stats"]:
            continue
        rises, scale = energy_rises(r["stats"])
        L.append("| %s | %d | %d | %.4g | %d | %.2g | %.1f |" % (
            case, len(r["stats"]) - 1,
            sum(int(s["retries"]) for s in r["stats"][1:]),
            min(s["min_J"] for s in r["stats"]), len(rises),
            max([x for _, x in rises] + [0]) / scale,
            r["stats"][-1]["wall_seconds"]))
    L.append("")
    rol = [b for b in BACKENDS if b.startswith("rol")]
    if any(r["backend"] in rol for r in results):
        L.append("## ROL against Newton (stable_neo_hookean)\n")
        L.append("Iterations summed over the accepted steps, retries, wall "
                 "time of the run (statistics.csv; a failed run: the "
                 "process time), and the verdict; see the notes below. "
                 "The ROL wall times are loaded (one run at a time next to "
                 "other sessions' builds and runs; newton's column "
                 "ran two at a time): run by hand one after the other, at "
                 "another moment on the same machine, "
                 "contact_ball_drop_0.3 took 9.2 s with newton, 9.3 s with "
                 "rol-ls and 12.6 s with rol-tr (build 68a53ab, whose "
                 "ball-drop iteration counts the final build repeats "
                 "exactly; finding 14).\n")
        L.append("| case | " + " | ".join(
            "%s it / retries / s" % b for b in ["newton"] + rol) + " |")
        L.append("|---" * (len(rol) + 2) + "|")
        for case in CASES:
            row = [case]
            for b in ["newton"] + rol:
                r = by.get((case, b, "stable_neo_hookean"))
                if not r:
                    row.append("—")
                    continue
                steps = r["stats"][1:]
                wall = (r["stats"][-1]["wall_seconds"] if r["stats"] and
                        r["returncode"] == 0 else r["elapsed"])
                row.append("%d / %d / %.1f%s" % (
                    sum(int(s["newton_iterations"]) for s in steps),
                    sum(int(s["retries"]) for s in steps), wall,
                    "" if judge(r)[0] else " FAIL"))
            L.append("| " + " | ".join(row) + " |")
        L.append("")
    L.append("## Every failure, and why\n")
    for r in results:
        ok, why = judge(r)
        if ok:
            continue
        L.append("- **%s / %s / %s** — %s; report: `%s`. %s" % (
            r["case"], r["backend"], r["material"], why,
            r["error"][:300] or "(none)", explanation(r)))
    L.append("")
    L.append(NOTES)
    doc = os.path.join(root, "doc", "robustness.md")
    # the section of bench/hard_cases --integrators stays at the end
    import hard_integrators
    kept = (hard_integrators.keep_section(open(doc).read())
            if os.path.exists(doc) else "")
    with open(doc, "w") as f:
        f.write("\n".join(L) + "\n" + kept)
    print("wrote doc/robustness.md (%d of %d pass)" % (npass, n))


# Hand-written findings appended to the generated document.
NOTES = """## Near incompressibility: locking (ctest hard_near_incompressible)

Static sag of the clamped bar under gravity (8x2x2 cells, E = 1e8, newton,
stable_neo_hookean, quadrature-point projection), tip deflection in mm and
Newton iterations (measured with `tests/hard/check_incompressible.py`):

| nu | Q1 tip | Q1 it | Q2 tip | Q2 it | Q1/Q2 |
|---|---|---|---|---|---|
| 0.45 | 7.70 | 3 | 13.78 | 4 | 0.56 |
| 0.49 | 5.57 | 3 | 13.02 | 8 | 0.43 |
| 0.499 | 2.58 | 3 | 12.66 | 11 | 0.20 |

Q1 locks (shear locking already at nu = 0.45 on this coarse mesh, plus
volumetric locking: the deflection falls by 3x towards nu = 0.5); Q2 changes
by 8% (beam theory predicts ~14.7 mm, independent of nu). Newton's
iterations grow with lambda/mu for Q2 (4 -> 11): the first full step from
the undeformed bar overshoots (|g| 6.8 -> 6.2e3 in the iteration log) and the
energy line search recovers.

## Energy rises (reference configuration)

Backward Euler only guarantees E_{n+1} <= E_n for convex W; the inverted
starts are far from convex, so a rise of the total energy is not by itself
a solver error. Measured with newton / stable_neo_hookean: inversion_mirror
1 rise, inversion_point 7 rises (while leaving the unstable F ~ 0 state),
contact_squeeze 94 (the closing plates do work on the bar: moving obstacles
put energy in), none in the other cases (table above). The huge-dt runs
never exceed E_0.

## Findings (bugs and weaknesses)

1. **Newton stall with quadrature-point projection near rest** (fixed).
   `build/vbe run parameters/hard/huge_dt.prm --set "Time/Time step=0.05"`
   stalled at steps 22, 24, 28 (100 iterations, step lengths 2.9e-11, |g|
   fixed at 2.1e-5 N > 1e-6): the predicted decrease was below the round-off
   of E and the projected step did not halve |g|. The line search now
   estimates E's round-off from the summed size of its pieces and, inside
   that band, accepts a shorter step that lowers |g|; the ctest
   `hard_huge_dt_0.05` (criterion: no retries) passes.
2. **KINSOL fixed_point stops before the common measure is met** (bug):
   attempts end at |g| just above the target (huge_dt_1: 6.2e-5, 1.8e-5,
   1.6e-5 vs 1.5e-5; near_incompressible nu 0.49: 9e-6 vs 6.8e-6), so
   correct-but-unfinished steps are rejected and dt is halved for nothing
   (huge_dt: 5 to 23 retries; contrast: 2 retries that change the answer
   by 1%).
3. **relative_gradient has no round-off floor** (weakness): when the
   predictor is already at equilibrium, Tolerance |g_0| falls below the
   gradient's round-off (~5e-10 N for the E = 1e8 bar), the step cannot
   converge, and halving dt makes the predictor better and the target
   smaller: with the default Absolute tolerance 1e-10, huge_dt at dt = 0.05
   failed at the minimum time step ("no convergence in 100 iterations
   (|g| = 0.000000)"). The hard scenes set Absolute tolerance = 1e-6 where
   this happens (huge_dt, near_incompressible, stiffness_contrast).
4. **Failing quasi-static steps with constant loads were retried** down to
   the minimum dt although the problem does not change (near_incompressible
   took 186 s to fail with Tolerance 1e-8). Fixed: a static problem without
   prescribed motion is not retried.
5. **An infeasible initial state was retried** too (neo_hookean on an
   inverted start halved dt down to the minimum before reporting "the
   initial guess is infeasible"). Fixed: when the minimizer starts from an
   infeasible x_n and nothing moves the boundary, the step is not retried.
6. **Projected Newton converges linearly at extreme stretch/twist**: up to
   60 (stretch) and 105 (twist) iterations per load step, because the
   quadrature-point projection clamps the negative eigenvalues of the
   laterally compressed/sheared tangent; the scenes allow 200 iterations.
   KINSOL fixed_point with Anderson acceleration needs far fewer.
7. **Too large a dt can trap an inverted start** (model behaviour, not a
   bug): inversion_mirror with dt = 0.05 instead of 0.01 (newton,
   stable_neo_hookean) converges every step but ends at rest in a tangled
   local minimum, W = 24652 J (10% of W_0), min J = -0.27: backward Euler
   at large dt is nearly a static minimization and stops in the nearest
   local minimum; the resolved dynamics (dt = 0.01) carry the body
   through to the rest shape. The scenes use dt = 0.01 (point: 0.02).
8. **cg + amg is a direct solve on small meshes**: on 16x2x2 cells (459
   dofs) ML's coarse level is the whole problem and cg reports 1 iteration
   per solve; the contrast scene uses 32x4x4 cells (2475 dofs: 12 cg
   iterations per Newton iteration, 65 for gmres + ilu).
9. **KINSOL fixed_point converges to another critical point** (wrong
   answer that passes the convergence test): extreme_stretch with
   stable_neo_hookean / fixed_corotated ends 3% / 2% above newton's
   energy (see the failure list). Any backend that solves grad E = 0
   without looking at E can do this; only the energy comparison catches it.
10. Wall-clock caveat: the matrix ran 2 jobs at a time on a 2-core machine
   shared with other builds, and the rol-tr and rol-ls columns were rerun
   one at a time while other sessions built and ran vbe; a
   run's cell time is its own statistics.csv wall time (failed runs: the
   process time, including ~2 s start-up). Compare times only within a
   column, or roughly.
11. **The shipped impact ends on an unstable equilibrium** (model
   behaviour, found by the contact cases): contact_impact / newton passes
   but with 10 to 13 retries ('no convergence in 50 iterations' at
   dt = 0.1 from step 5 on) and 8 to 31 iterations per step at dt = 0.05.
   The disc's boundary is a 16-gon; it lands on its bottom vertex and
   stays balanced there (the next nodes are 3.4 mm above the floor, so one
   node carries the weight). On a frictionless floor that is a saddle of
   E_n at dt = 0.1 (at dt = 0.05 the 4x stiffer inertia term still keeps a
   minimum next to x_n). Newton with the exact Hessian (the scene's
   Hessian projection = none) converges to the saddle in 2 to 4
   iterations per step; the projected Newton leaves it (|g| grows by 1.9x
   per iteration along the tipping mode while E_n falls). `build/vbe run
   parameters/contact_impact.prm --set "Nonlinear solver/Hessian
   projection=quadrature_point" --set "Nonlinear solver/Maximum
   iterations=300" --set "Materials/Material 0/Model=stable_neo_hookean"
   --set "Time/End time=3"`: the disc rolls by 33.8 degrees (11.25 onto
   its first facet, then one facet of 22.5 more) and rests on a facet,
   total energy -30.94 J against -30.70 J balanced on the vertex.
12. **Projected Newton on the squeezed bar**: 6 to 7 iterations per step
   (587 to 649 over its 100 steps; the shipped scene, projection none: 2 to
   3). With the first contact weights (each face's area split evenly among
   its nodes) it needed 40 to 50 and one step was retried: the uneven
   weights left the degree-2 faces wavy against the plates, and the
   quadrature-point projection clamps the negative eigenvalues that this
   bending creates (finding 6). The weights are now the shape functions'
   integrals (doc/contact.md).

13. **ROL's first trust-region radius** (weakness of the ROL backend,
   fixed in the final build 896f86c; contact_impact remains). ROL sees
   f = (E - E_0) / S with S the round-off scale of E (1.5e9 for the
   E = 1e8 bar), so f and its derivatives are 1e-9 to 1e-6. Three
   builds: the first used ROL's Cauchy-point estimate
   (TRUtils::initialRadius), which on f falls back to |grad f| (delta_0 =
   8.3e-9 on near_incompressible Q1: its first 7 CG steps ended at the
   radius); 68a53ab started the first step at 0.01 body sizes and later
   steps at the radius the previous one ended with, a length where
   truncated CG measures the step in the preconditioner's norm (on
   near_incompressible nu 0.49 delta_0 = 1.01e-2 against snorm = 5.8e-5
   for the full Newton step, which moves a node by 1.30e-2 m: 175 times
   inside the radius); the final build starts every time step unbounded
   (`ROL/Initial radius` = 0, the subproblem's full step first; a
   positive value is in ROL's norm) with the radius floor relative to the
   first trial step. rol-tr iterations, Cauchy -> 0.01 -> unbounded
   (newton), the same for the three materials: near_incompressible Q1
   13 -> 3 -> 3 (3), Q2 nu 0.49 14 -> 10 -> 10 (8), Q2 nu 0.499 18 -> 13
   -> 13 (11); huge_dt_1 17 -> 9 -> 9 (9), huge_dt_0.2 46 -> 38 -> 38
   (38), huge_dt_0.05 102 -> 95 -> 95 (95 to 98); contrast 39 and 42 ->
   36 -> 36 (35). The inverted starts, whose first Newton steps the 0.01
   radius cut (+1 to +2: inversion_mirror 250), now have newton's counts
   (248), and so do 21 of the 48 completed runs (before 12); extreme_twist
   2092 / 2063 / 1962 against 2093 / 2064 / 1963 (newton 2090 / 2061 /
   1959). Q2's 2 extra iterations are not the radius: `build/vbe run
   parameters/hard/near_incompressible.prm --set "Materials/Material
   0/Poisson's ratio=0.49" --set "Nonlinear solver/Backend=rol" --set
   "Nonlinear solver/Hessian projection=quadrature_point" --set
   "Nonlinear solver/ROL/Output level=1"`: delta_0 = inf, the first
   trial (the full projected Newton step, snorm 5.76e-5) raises E and is
   rejected (newton's line search takes 1/2 of it, rol-ls 1/4 at nu
   0.499), delta = 1.44e-5 (1/4 of it), iterations 2 and 3 end at the
   radius, 4 to 10 are interior. contact_impact is not helped: the full
   step and the quarter step of the first attempt both reach the floor,
   after which ROL's own update (x 2.5 per accepted boundary step, 1/16
   of a refused trial) makes the radius saw-tooth down by 0.39 per
   cycle, and the first step still fails at dt = 0.1, 0.05 and 0.025 s
   (failure list, contact_impact / rol-tr / neo_hookean): 386 / 499 /
   327 iterations and 16 / 15 / 12 retries (68a53ab: 397 / 486 / 345 and
   18 / 15 / 13; Cauchy: 432 / 311 / 272 and 10 / 12 / 1; newton 272 /
   284 / 282 and 13 / 10 / 11). Where the first steps end at a small dt,
   backward Euler damps the impact less and the disc bounces: rol-tr /
   fixed_corotated, after steps down to dt = 1.6e-3 s, rises 0.36 m and
   lands again at t = 0.62 s, rol-tr / stable_neo_hookean rises 7.7 cm
   (2.4 cm with 68a53ab), while newton's and rol-ls's discs, at dt >=
   0.05 s, stay within 0.1 mm of the floor; the forces at t = 1 s agree
   with newton's within 1% all the same (300.34 / 302.25 N against
   300.33 / 301.18 N).
14. **AMG reuse in the ROL backend** (performance, fixed). The backend
   rebuilt the AMG hierarchy at every Hessian, and the three ROL runs of
   contact_ball_drop_0.3 (1551 dofs: Solver = auto is cg + amg) timed out
   at 60 s (by hand, rol-tr / fixed_corotated: linear setup 43.2 s of
   53.6 s, 312 setups at 0.14 s). ROL's CG iterations (the Hessian
   products since the last setup, against `Krylov relative tolerance`)
   now feed newton's adaptive reuse. In the matrix (loaded, finding 10)
   the nine ball-drop runs pass: rol-tr 29.0 / 23.2 / 18.4 s with the
   final build (26.2 / 35.7 / 33.8 s with 68a53ab, 52.3 s and two
   timeouts before the reuse), rol-ls 18.5 / 19.6 / 19.2 s (18.7 / 24.7 /
   23.4 s; before 36.6, 41.5 s and a timeout), newton 19.0 / 25.4 / 25.6
   s (two at a time); the iteration counts of the two builds are the
   same, so the times differ by the load only. By hand (build 68a53ab),
   stable_neo_hookean, one run after the other: newton 9.2 s (linear
   setup 5.2 s for 313 setups), rol-ls 9.3 s (6.2 s, 306), rol-tr 12.6 s
   (7.5 s, 355), rol-tr with `Linear solver/AMG reuse = interval` (rebuild
   interval 1, the old behaviour) 33.4 s (28.8 s, 317: 0.09 s per
   rebuild), and never rebuilt (interval 100000) 11.3 s with 0.2 ms per
   setup but 432 iterations, 5966 linear iterations and 7 retries.
   rol-ls's iterations hardly change (306 / 310 / 317 against 306 / 309
   / 317). rol-tr's do: 378 against 328 with a rebuild at every Hessian,
   23 against 11 trial points through the floor refused, 1166 against
   656 linear iterations (355 against 317 setups). The final build
   (unbounded first radius at every step) repeats these counts exactly;
   remeasured with it by hand, one run after the other but more loaded
   (load average 4 to 5 on 2 cores): 32.7 s (linear setup 19.6 s)
   against 93.3 s (83.2 s) with the rebuild, the same ratio of about 2.7
   as the 12.6 s against 33.4 s above. The extra iterations are all in
   five landing steps (steps 25 to 27, 72 and 75: 21, 11, 28, 21, 28
   against 13, 8, 16, 11, 11). Truncated CG measures step and radius in
   the preconditioner's norm, so a lagged hierarchy changes the trust
   region's shape, not only CG's speed: in step 27 (ROL/Output level =
   1, build 68a53ab) the boundary step of 7.7e-3 in iteration 10 is accepted with a
   fresh hierarchy and reaches the floor with the lagged one, which then
   needs 28 iterations instead of 16. A weakness of the reuse test: a
   truncated CG that stops at the radius after one iteration (most
   iterations of a landing) counts as one that reduced the residual by
   1e-4 in one iteration, i.e. as an excellent preconditioner.
15. **ROL's iteration log rows** (reporting, fixed in part). The ROL rows
   now have the line search's step (incompressible_q2_nu0.499 / rol-ls:
   step_length 0.25 in iteration 1, ROL's alpha), the linear iterations
   since the previous row (Hessian products plus preconditioner
   applications or solver iterations, a rejected trust-region trial's
   included: 4 in rol-tr's first row there, 2 in the others) and
   energy_noise (3.3e-5 J there); failure reports no longer repeat "after
   N iterations"; the direction column names the ROL method ('trust
   region (truncated_cg)', 'line search (newton_krylov)'; until 896f86c
   it said newton in every ROL row). Still: a failure's |g| is printed
   with 6
   decimals, so contact_impact / rol-tr / neo_hookean reports 'no
   convergence in 50 iterations (|g| = 0.000000)' at dt = 0.1 s in steps
   12 to 14 (target 1e-9 |g_0|; newton's reports do the same, finding 3);
   and, independent of the backend, the log repeats the last failed
   attempt of a step that fails at the minimum time step (attempts 0 to
   7 for 7 attempts, the last two identical; newton too).
16. **Contact between bodies** (issue 24; rows contact_two_balls and
   contact_block_stack, added later and run alone, with a copy of the
   build of 2026-12-17 07:36 UTC (commit 6cff6e8 and the work in progress
   on it): `bench/hard_cases --only two_balls,block_stack --merge`, 30
   runs, 2 at a time, 259 s; the other rows were not rerun). Both scenes
   have a single material id (0) shared by all bodies, so each material
   column sets `Materials/Material 0/Model` and applies to every body;
   none of the columns had to be skipped. newton, rol-tr and rol-ls pass
   all 12 runs without a retry: the balls keep momentum_x = 3.0792 kg m/s
   in every printed digit, their end probes agree with newton's to 2e-10
   (rol-tr) and 4e-11 (rol-ls) of their displacement (kinsol-ls: 1.7e-9),
   the stack's floor carries 31.7843999659 N in all 9 runs, the weight
   (31.7844 N). KINSOL fails
   9 of 12 runs (kinsol-ls passes the balls): fixed_point's chord Hessian
   of the step's start has no barrier stiffness when contact begins
   within a step (as in the ball drop), and its failed attempts then hit
   a bug of the surface guard of the non-newton backends: the retry's
   x_n is refused as 'the initial guess is infeasible', which also stops
   the retries (failure list); kinsol-ls on the stack meets the
   round-off floor of finding 3 once the stack is at rest (target
   3.1e-10 N, KINSOL ends at 3.3e-10 to 4.5e-10 N).

## ROL (rol-tr, rol-ls)

The matrix above is the current default, `ROL/Initial radius` = 1 (in
ROL's trust-region norm; the preconditioner's for truncated CG): rol-tr
passes 52 of 54 and rol-ls 51 (the whole matrix 217 of 270 before
the two rows of finding 16, 238 of 300 with them); rol-tr's
contact_impact / neo_hookean now passes (414 / 482 / 335 iterations on
contact_impact against newton's 272 / 284 / 282), and rol-tr totals 14170
iterations against newton's 13692. The numbers below were measured with
the build before it (896f86c: `ROL/Initial radius` = 0, every time step's
first trial unbounded), which differs from the default only in rol-tr:
14151 iterations in total, 52 -> 51 passes. In both, where the inverse ROL
asks for is not positive the projected Hessian takes over for the rest of
the step.
ROL minimizes E itself, as newton does, so it passes where KINSOL
linesearch fails for want of an energy merit function: all 9
near_incompressible runs (rol-ls in newton's 3, 8 and 11 iterations;
rol-tr in 3, 10 and 13, finding 13), extreme_stretch with all three
materials (kinsol-ls: 3 iterations, then its residual line search fails;
both ROL columns end in newton's minimum, within the 1e-6 energy
criterion) and contact_impact with stable_neo_hookean and fixed_corotated
(kinsol-ls and kinsol-fp-aa fail all three: the +inf of a penetrating
trial point makes ROL's trust region shrink and its line search backtrack,
where KINSOL gives up). It also has none of kinsol-fp-aa's spurious
retries (huge_dt, contrast). rol-tr and rol-ls pass 51 of 54 runs each,
the same runs as with build 68a53ab. The remaining failures are newton's
(the fixed_corotated kink, 2 per column: every iteration accepted at
full length, the projected direction creeps) and a reference that is
still moving (contact_impact / neo_hookean, 1 per column: rol-tr's own
disc is still rolling at t = 1 s too, rol-ls's is at rest): none is a
wrong answer. projected_fallbacks is 0 in all 108 runs: the matrix uses
`Hessian projection = quadrature_point`, so the matrix ROL inverts is
already positive semi-definite (the fallback is for projection none).

Iterations against newton, over the runs that both complete (exit 0,
every step converged: contact_impact / neo_hookean counts, the refused
inverted starts do not), 48 per column. rol-ls is unchanged by the final
build, run for run: it takes newton's iterates, identical sums in 29
runs, within 3% in all but 2 (contact_impact with fixed_corotated and
neo_hookean, where a different dt sequence after the first retries gives
251 and 247 iterations against 284 and 282, with 4 and 3 retries against
10 and 11); in total 13603 against 13692. With a direct solver its CG is
one exact solve and roundoff_backtracking is newton's rule, so this is
newton's algorithm under another driver. rol-tr is identical to newton
in 21 runs (68a53ab: 12) and within 3% in 32 (32): the unbounded first
trial gives the inverted starts newton's counts (the 0.01 radius cost 1
to 2 there) and takes 1 off extreme_twist and up to 5 off
extreme_stretch; on the 39 runs without contact 10148 against 10126
(68a53ab 10173, the Cauchy estimate 10285), the rest being Q2 near
incompressibility (+2: a rejected full first step and two steps at the
radius, finding 13), extreme_twist (+2 to +3), contrast (+1) and
huge_dt_0.05 (-1 and -3). With contact it takes more:
contact_impact 386 / 499 / 327 against 272 / 284 / 282 (the first step
still fails three times against the floor: the unbounded first trial
reaches it, finding 13), contact_ball_drop_0.3 378 / 362 / 402 against
313 / 315 / 318 (unchanged: the lagged AMG changes the trust region,
finding 14), and fewer at contact_squeeze (549 to 551 against 587 to
598); in total 14151 against 13692 (68a53ab 14192). Wall times are
comparable only roughly: the ROL columns ran one at a time while other
sessions built and ran on the machine, the others two at a time (finding
10); run by hand one after the other (build 68a53ab, the same ball-drop
iterations), the ball drop takes newton 9.2 s, rol-ls 9.3 s and rol-tr
12.6 s.

Reproduce: `bench/hard_cases` (300 runs, 2 at a time; the 135 without
contact and ROL took about 6 minutes; set `VBE` to another binary),
`bench/hard_cases --from-json` rewrites this file from
`doc/results/robustness/matrix.json`; `bench/hard_cases --only contact
--merge --jobs 1` runs the contact runs alone and merges them into it (27
runs without ROL: 241 s, one at a time); `bench/hard_cases --backends
rol-tr,rol-ls --merge --jobs 1` runs the two ROL columns (108 runs, 387 s
one at a time, next to other sessions' builds and runs) and keeps the other
backends' results; `bench/hard_cases --only two_balls,block_stack --merge` runs the two
contact-between-bodies rows (30 runs, 259 s two at a time; `--only` takes
comma-separated words); `ctest -L hard` runs the reference configurations
of the cases without contact (13 tests, about 30 s on 2 cores).

"""
