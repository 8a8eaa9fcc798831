"""Cases, pass criteria and the report of bench/hard_cases (standard
library; matplotlib only for the energy plot)."""
import math
import os

KEEP = ("step", "time", "dt", "newton_iterations", "linear_iterations",
        "retries", "gradient_norm", "elastic_energy", "kinetic_energy",
        "gravitational_energy", "total_energy", "min_J", "converged",
        "wall_seconds", "projected_fallbacks", "regularized_fallbacks",
        "gradient_fallbacks", "feasibility_cuts", "barrier_energy",
        "min_distance", "contact_force")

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
}
KLU_TIP = {"stable_neo_hookean": -0.0589163141}


def energy_rises(stats, relative=1e-8):
    scale = max([abs(r.get(k, 0.0)) for r in stats for k in
                 ("elastic_energy", "kinetic_energy", "gravitational_energy",
                  "barrier_energy")] + [1e-300])
    E = [r["total_energy"] for r in stats]
    return [(int(stats[n]["step"]), E[n] - E[n - 1]) for n in
            range(1, len(E)) if E[n] > E[n - 1] + relative * scale], scale


REFERENCE_W = {}   # (case, material) -> final W of newton, set by write()
REFERENCE_F = {}   # (case, material) -> final contact force of newton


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
    return False, "unknown case kind"


def cell(r):
    ok, why = judge(r)
    steps = r["stats"][1:]
    it = sum(int(s["newton_iterations"]) for s in steps)
    # a failed run's statistics stop before the failed step: use the
    # process time (includes start-up, ~2 s) for it
    wall = (r["stats"][-1]["wall_seconds"] if r["stats"] and
            r["returncode"] == 0 else r["elapsed"])
    return "%s<br>%d it, %.1f s<br>%s" % ("pass" if ok else "**FAIL**", it,
                                          wall, why)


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
    "fixed_corotated above: ROL takes Newton's iterates exactly. rol-tr's "
    "truncated CG, preconditioned by klu (an exact inverse of the "
    "projected Hessian), stops after 1 iteration at the projected Newton "
    "step inside the radius, and all 700 trust-region iterations of the 7 "
    "attempts are accepted with rho >= 0.9, so the radius only grows (by "
    "2.5 per iteration, to %s at the end of the last attempt); rol-ls's "
    "line search accepts alpha = 1 at every iteration. Both end at "
    "newton's |g|, %s N (target %s N = 1e-6 |g_0|), still falling only "
    "linearly (%s over the last 10 iterations, steps of %s m). Neither "
    "globalization can help: the full steps are accepted, and it is the "
    "projected direction that creeps.")
ROL_BALL_DROP_TIMEOUT = (
    "Too slow, not wrong: the run was stopped at 60 s (%s). Run to the end "
    "by hand it passes: %s, every step converged, min distance and final "
    "force equal to newton's to 8 digits. The time goes into the linear "
    "setup: 1551 dofs, so Solver = auto is cg + amg, and the ROL backend "
    "rebuilds the AMG hierarchy at every Hessian (forget_preconditioner() "
    "in set_up_solver; rol_minimizer.h: ROL's CG reports nothing by which "
    "to judge a lagged one), while newton keeps it across iterations and "
    "steps (AMG reuse = adaptive). Measured by hand (fixed_corotated, "
    "rol-tr, the machine shared with another job): linear setup 43.2 s of "
    "53.6 s for 312 setups (0.14 s each) against newton's 7.96 s of 22.3 s "
    "for 315; newton with AMG reuse = interval, rebuild interval 1 needs "
    "78 s (63.6 s in the setup); rol-tr with Linear solver/Solver = mumps "
    "19.3 s (neo_hookean).")
EXPLANATIONS[:0] = [
    (("inversion_mirror", b, "fixed_corotated"),
     ROL_KINK % ("inversion_mirror", "2.6e36 m", "62.998088", "0.135",
                 "113.7 -> 63.0", "1.5e-7"))
    for b in ("rol-tr", "rol-ls")] + [
    (("inversion_point", b, "fixed_corotated"),
     ROL_KINK % ("inversion_point", "7.5e36 m", "2.092699", "0.072",
                 "3.66 -> 2.09", "5e-8"))
    for b in ("rol-tr", "rol-ls")] + [
    (("contact_impact", b, "neo_hookean"),
     "Not a solver failure: the reference moves. Every step converged and "
     "nothing penetrated; the criterion compares the force at t = 1 s with "
     "newton's, and newton / neo_hookean is not at rest then: it stays "
     "balanced on the bottom vertex (the saddle of finding 11) until t = "
     "0.85 s, tips off in the step to t = 0.95 s and at t = 1 s is still "
     "rolling (kinetic energy 0.12 J, E = -30.81 J, F = 303.43 N, 1%% "
     "above the weight). ROL's first step took dt = 0.1 s at once "
     "(newton's was retried at 0.05 s), so its dt sequence and its path "
     "differ: the disc tips off in the step to t = %s s and is at rest on "
     "a facet at t = 1 s (kinetic energy %s J, E = %s J, the -30.94 J "
     "of finding 11's rest on a facet, F = %s N, the weight 300.33 N to "
     "1e-4). So the force differs from newton's by 3.1 N = %s, just over "
     "the 1%% limit; "
     "against the weight (newton / stable_neo_hookean's force at rest, "
     "300.33 N) it would pass." % args)
    for b, args in (("rol-tr", ("0.35", "1.3e-4", "-30.937", "300.34",
                                "1.02%")),
                    ("rol-ls", ("0.45", "1.4e-4", "-30.936", "300.30",
                                "1.03%")))] + [
    (("contact_ball_drop_0.3", b, m), ROL_BALL_DROP_TIMEOUT % args)
    for b, m, args in (
        ("rol-tr", "fixed_corotated",
         ("57 of 75 steps done, t = 0.228 s", "55.6 s, 323 iterations "
          "against newton's 315")),
        ("rol-tr", "neo_hookean",
         ("71 of 75 steps done, t = 0.284 s", "70.9 s, 330 iterations "
          "against newton's 318")),
        ("rol-ls", "neo_hookean",
         ("all 75 steps written at 59.1 s, the process not yet ended",
          "65.7 s, 317 iterations against newton's 318")))]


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
    rows = int(math.ceil(len(cases) / cols))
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
             "(preconditioned by the Linear solver section, the radius "
             "from ROL's Cauchy-point estimate at the first step and "
             "carried from step to step); rol-ls: ROL's line search with "
             "the newton_krylov direction and roundoff_backtracking "
             "(the ROL defaults of `Nonlinear solver / ROL`). The matrix "
             "lowers "
             "`Minimum time step` so that at most about 6 halvings are tried"
             " per failed step, and stops a run after %d s.\n" % 60)
    L.append("Cell: pass/FAIL, Newton (or KINSOL, or ROL) iterations summed "
             "over the accepted steps (a run that fails in its first step "
             "shows 0), the run's wall time from statistics.csv, and the "
             "deciding measurement.\n")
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
    if png:
        L.append("![total energy per step](results/robustness/energy.png)\n")
        L.append("Total energy per step (line style: backend, colour: "
                 "material; recovery cases on a symlog axis).\n")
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
                 "process time), and the verdict; see the notes below.\n")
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
    with open(os.path.join(root, "doc", "robustness.md"), "w") as f:
        f.write("\n".join(L) + "\n")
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
   shared with other builds; a run's cell time is its own statistics.csv
   wall time (failed runs: the process time, including ~2 s start-up).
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

13. **ROL's first trust-region radius is far too small on the scaled
   objective** (weakness of the ROL backend): ROL sees f = (E - E_0) / S
   with S the round-off scale of E (1.5e9 for the E = 1e8 bar), so f and
   its derivatives are 1e-9 to 1e-6, and ROL's Cauchy-point estimate of
   the initial radius (TRUtils::initialRadius) compares g^T B g and its
   cubic term with an absolute eps: it falls back to the step length 1
   along -grad f and returns a radius of |grad f|. `build/vbe run
   parameters/hard/near_incompressible.prm --set "Discretization/Finite
   element degree=1" --set "Nonlinear solver/Backend=rol" --set
   "Nonlinear solver/Hessian projection=quadrature_point" --set
   "Nonlinear solver/ROL/Output level=1"`: delta_0 = 8.254411e-09 m =
   gnorm, the CG steps of the first 7 iterations end at the radius
   (flagCG 3) while it grows by 2.5 per iteration, 13 iterations against
   newton's 3; with `ROL/Initial radius = 0.01` 3 (Q2: 10 and 13 against
   14 and 18, newton 8 and 11). The same costs 6 to 8 iterations in the
   first huge_dt step (huge_dt_1: delta_0 = 5.9e-7 m, and the radius
   reaches the step sizes of 1e-4 m only in iteration 7). The shift and
   scale "change no step" of the Newton-type directions, but they do
   change this estimate.
14. **The ROL backend rebuilds the AMG hierarchy at every Hessian**
   (performance): the three ROL timeouts in contact_ball_drop_0.3 (1551
   dofs, cg + amg) spend 81% of the run in the linear setup (0.14 s per
   setup against newton's 0.025 s with adaptive reuse); with a direct
   solver the same run takes 19 s. See the failure list.
15. **ROL's iteration log rows are incomplete** (reporting): every ROL row
   of `Iteration log` has step_length 1, linear_iterations 0 and
   energy_noise 0, also where ROL's line search cut the step
   (incompressible_q2_nu0.499 / rol-ls: ROL's own table shows alpha =
   0.25 in iteration 1, the log 1). Independent of the backend, the log
   repeats the last failed attempt of a step that fails at the minimum
   time step (attempts 0 to 7 for 7 attempts, the last two identical;
   newton too).

## ROL (rol-tr, rol-ls)

ROL minimizes E itself, as newton does, so it passes where KINSOL
linesearch fails for want of an energy merit function: all 9
near_incompressible runs (rol-ls in newton's 3, 8 and 11 iterations;
rol-tr in 13, 14 and 18, finding 13), extreme_stretch with all three
materials (kinsol-ls: 3 iterations, then its residual line search fails;
both ROL columns end in newton's minimum, within the 1e-6 energy
criterion) and contact_impact with stable_neo_hookean and fixed_corotated
(kinsol-ls and kinsol-fp-aa fail all three: the +inf of a penetrating
trial point makes ROL's trust region shrink and its line search backtrack,
where KINSOL gives up). It also has none of kinsol-fp-aa's spurious
retries (huge_dt, contrast). Its failures are newton's (the
fixed_corotated kink, 2 per column), a reference that is still moving
(contact_impact / neo_hookean) and the run time of the AMG setup
(contact_ball_drop_0.3, 3 runs): none is a wrong answer, and run to the
end the ball drops pass.

Iterations against newton (the runs both pass, 47 per column): rol-ls
takes newton's iterates: identical sums in 29 runs, within 3% in all but
2 (contact_impact with fixed_corotated and neo_hookean, where a different
dt sequence after the first retries gives 251 and 247 iterations against
284 and 282, with 4 and 3 retries against 10 and 11); in total 13285
against 13374. With a direct solver its CG is one exact solve and
roundoff_backtracking is newton's rule, so this is newton's algorithm
under another driver. rol-tr is identical on the
inverted starts (truncated CG ends inside the radius, every step is
accepted with rho >= 0.9, and the radius only grows), costs 4 to 10 more
iterations wherever it starts afresh (huge_dt, near_incompressible,
contrast: finding 13), needs fewer at contact_squeeze (553 to 555 against
587 to 598) and takes other paths through contact_impact's failed first
steps (432 iterations and 10 retries with stable_neo_hookean); 13289
against 13059 in total. Wall times are comparable only roughly: the ROL
columns ran one at a time on a machine shared with another job, the
others two at a time (finding 10).

Reproduce: `bench/hard_cases` (270 runs, 2 at a time; the 135 without
contact and ROL took about 6 minutes; set `VBE` to another binary),
`bench/hard_cases --from-json` rewrites this file from
`doc/results/robustness/matrix.json`; `bench/hard_cases --only contact
--merge --jobs 1` runs the contact runs alone and merges them into it (27
runs without ROL: 241 s, one at a time); `bench/hard_cases --backends
rol-tr,rol-ls --merge --jobs 1` runs the two ROL columns (108 runs, 552 s
one at a time) and keeps the other backends' results; `ctest -L hard`
runs the reference configurations of the cases without contact (13 tests,
about 30 s on 2 cores).

"""
