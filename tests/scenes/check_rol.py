#!/usr/bin/python3
"""The ROL backend (Nonlinear solver/Backend = rol) against Newton.

Cases:
  default_match      the default scene shortened to 0.1 s: ROL's trust
                     region (truncated CG, dogleg; KLU and CG + AMG) and
                     line search (Newton-Krylov, L-BFGS) converge at every
                     step and give Newton's probes and energies to within
                     the solver tolerance.
  two_ranks          the trust region on 2 ranks (CG + AMG) gives the
                     1-rank answer.
  near_incompressible  parameters/hard/near_incompressible.prm (Q1,
                     nu = 0.499): KINSOL linesearch fails, ROL's trust
                     region and line search converge to Newton's answer.
  indefinite         parameters/compare_large_dt.prm to 0.5 s (exact
                     Hessian, dt = 0.1 s): where H^-1 is not positive the
                     projected Hessian takes over (counted), and every
                     accepted step meets the common test by its own
                     iteration log (|g| <= Tolerance |g_0|), never by a
                     zero step.
  feasibility        parameters/hard/extreme_stretch.prm stretched 4x in
                     one step with Neo-Hookean (undefined at J <= 0): ROL
                     meets trial points with J <= 0, refuses them (+inf),
                     and still converges to Newton's answer with J > 0.

Tolerances: each backend stops at |g| <= tau |g_0| (the scene's relative
gradient test, tau = Tolerance). Two such solutions of one step differ by
at most about tau times the step's correction, and the differences of the
steps add up: over N steps the probes may differ by N tau times the
largest displacement. The checks allow 10 N tau (a factor 10 for the
conditioning of H), far below any difference of method.
"""

import os
import sys

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import scene_common as sc  # noqa: E402

ROL = ["Nonlinear solver/Backend=rol"]
KLU = ["Linear solver/Solver=klu"]
AMG = ["Linear solver/Solver=cg", "Linear solver/Preconditioner=amg"]
LINE_SEARCH = ["Nonlinear solver/ROL/Step=line_search"]


def vbe_run(c, args, scene, label, sets, ranks=1, expect_success=True):
    """Runs scene with sets; returns (result, statistics rows, probe rows)."""
    out = sc.fresh_directory(os.path.join(args.work, label))
    cmd = sc.on_ranks(sc.vbe_command(args.vbe, "run", scene,
                                     sc.output_sets(out) + list(sets)),
                      ranks, args.mpiexec)
    result = sc.run(cmd, cwd=args.work)
    if expect_success:
        sc.require_success(c, result, label)
    return result, sc.statistics(out), sc.probes(out)


def scene_tolerance(scene):
    with open(scene) as f:
        for line in f:
            words = line.split("#", 1)[0].split("=")
            if len(words) == 2 and words[0].split() == ["set", "Tolerance"]:
                return float(words[1])
    return 1e-8


def check_all_converged(c, label, stats):
    steps = [r for r in stats if int(r["step"]) > 0]
    c.check(steps and all(int(r["converged"]) == 1 for r in steps),
            "%s: every step converged by the common measure" % label)
    c.check(all(r["min_J"] > 0 for r in steps),
            "%s: J > 0 at every step (min %.3g)" %
            (label, min(r["min_J"] for r in steps) if steps else 0))


def check_same_answer(c, label, reference, stats, probes, ref_probes, bound):
    """Probes and total energies of two runs agree to bound (relative to the
    largest displacement / energy of the reference)."""
    c.check(len(stats) == len(reference),
            "%s: %d steps, the reference %d" % (label, len(stats),
                                                len(reference)))
    scale = max(max(abs(r[k]) for r in ref_probes for k in ("ux", "uy", "uz")),
                1e-300)
    worst = max(abs(a[k] - b[k]) for a, b in zip(probes, ref_probes)
                for k in ("ux", "uy", "uz"))
    c.check(len(probes) == len(ref_probes) and worst <= bound * scale,
            "%s: probes within %.1e of the reference's (relative %.2e, "
            "displacement scale %.3g)" % (label, bound, worst / scale, scale))
    e_scale = max(max(abs(r["total_energy"]) for r in reference), 1e-300)
    e_worst = max(abs(a["total_energy"] - b["total_energy"])
                  for a, b in zip(stats, reference))
    c.check(e_worst <= bound * e_scale,
            "%s: total energies within %.1e of the reference's (relative "
            "%.2e)" % (label, bound, e_worst / e_scale))


def default_match(c, args):
    scene = args.scene
    short = ["Time/End time=0.1"]  # the default dt is 0.01
    tau = scene_tolerance(scene)
    _, ref, ref_probes = vbe_run(c, args, scene, "newton", short + KLU)
    n = len(ref) - 1
    bound = 10 * n * tau
    variants = {
        "rol-tr-tcg-klu": ROL + KLU,
        "rol-tr-dogleg-klu": ROL + KLU + [
            "Nonlinear solver/ROL/Trust-region subproblem=dogleg"],
        "rol-tr-tcg-amgcg": ROL + AMG,
        "rol-ls-newtonkrylov-klu": ROL + KLU + LINE_SEARCH,
        "rol-ls-lbfgs": ROL + LINE_SEARCH + [
            "Nonlinear solver/ROL/Line-search direction=lbfgs",
            "Nonlinear solver/Maximum iterations=5000"],
    }
    for label, sets in variants.items():
        # L-BFGS needs about 800 iterations per step here: 3 steps of it.
        steps = 3 if "lbfgs" in label else n
        _, stats, probes = vbe_run(
            c, args, scene, label,
            short + sets + ["Time/End time=%g" % (0.01 * steps)])
        check_all_converged(c, label, stats)
        n_probes = len(ref_probes) // (n + 1) * (steps + 1)
        check_same_answer(c, label, ref[:steps + 1], stats, probes,
                          ref_probes[:n_probes], bound)
        steps = [r for r in stats if int(r["step"]) > 0]
        c.check(all(r["energy_evaluations"] >= 1 for r in steps),
                "%s: evaluations are counted" % label)
        if "lbfgs" in label:
            c.check(all(r["hessian_evaluations"] == 0 for r in steps),
                    "%s: L-BFGS assembles no Hessian" % label)
        else:
            c.check(all(r["hessian_evaluations"] >= 1 for r in steps),
                    "%s: Hessian setups are counted" % label)


def two_ranks(c, args):
    if not args.mpiexec:
        c.fatal("two_ranks needs --mpiexec")
    scene = args.scene
    sets = ["Time/End time=0.1"] + ROL + AMG
    tau = scene_tolerance(scene)
    _, one, one_probes = vbe_run(c, args, scene, "one_rank", sets)
    _, two, two_probes = vbe_run(c, args, scene, "two_ranks", sets, ranks=2)
    check_all_converged(c, "two ranks", two)
    check_same_answer(c, "two ranks", one, two, two_probes, one_probes,
                      10 * (len(one) - 1) * tau)


def near_incompressible(c, args):
    scene = os.path.join(args.parameters, "hard", "near_incompressible.prm")
    tau = scene_tolerance(scene)
    sets = ["Discretization/Finite element degree=1",
            "Nonlinear solver/Hessian projection=quadrature_point"]
    result, _, _ = vbe_run(c, args, scene, "kinsol", sets + [
        "Nonlinear solver/Backend=kinsol",
        "Nonlinear solver/KINSOL/Strategy=linesearch"], expect_success=False)
    c.check(result.returncode != 0,
            "KINSOL linesearch fails on this case (exit %d; doc/robustness.md "
            "explains why), so the case tells the backends apart"
            % result.returncode)
    _, ref, ref_probes = vbe_run(c, args, scene, "newton", sets)
    for label, extra in (("rol-tr", ROL), ("rol-ls", ROL + LINE_SEARCH)):
        _, stats, probes = vbe_run(c, args, scene, label, sets + extra)
        check_all_converged(c, label, stats)
        check_same_answer(c, label, ref, stats, probes, ref_probes,
                          10 * (len(ref) - 1) * tau)


def feasibility(c, args):
    scene = os.path.join(args.parameters, "hard", "extreme_stretch.prm")
    tau = scene_tolerance(scene)
    sets = ["Materials/Material 0/Model=neo_hookean", "Time/Time step=1",
            "Nonlinear solver/Hessian projection=quadrature_point"]
    _, ref, ref_probes = vbe_run(c, args, scene, "newton", sets)
    for label, extra in (("rol-tr", ROL), ("rol-ls", ROL + LINE_SEARCH)):
        _, stats, probes = vbe_run(c, args, scene, label, sets + extra)
        check_all_converged(c, label, stats)
        cuts = sum(r["feasibility_cuts"] for r in stats)
        c.check(cuts > 0,
                "%s: trial points with J <= 0 were met and refused (%d): the "
                "case exercises the +inf of infeasible points" % (label, cuts))
        c.check(all(r["retries"] == 0 for r in stats),
                "%s: without a dt reduction" % label)
        check_same_answer(c, label, ref, stats, probes, ref_probes,
                          10 * (len(ref) - 1) * tau)


def indefinite(c, args):
    scene = os.path.join(args.parameters, "compare_large_dt.prm")
    tau = scene_tolerance(scene)
    _, stats, _ = vbe_run(c, args, scene, "rol-tr", ROL + KLU + [
        "Time/End time=0.5", "Nonlinear solver/Iteration log=it.csv"])
    check_all_converged(c, "rol-tr", stats)
    c.check(sum(r["projected_fallbacks"] for r in stats) > 0,
            "the exact Hessian's inverse was not positive somewhere and the "
            "projected Hessian took over (the case exercises the fallback)")
    attempts = sc.last_attempts(sc.read_csv(os.path.join(args.work, "rol-tr",
                                                         "it.csv")))
    for row in stats:
        step = int(row["step"])
        if step == 0:
            continue
        mine = attempts[step]
        g0, g = mine[0]["gradient_norm"], mine[-1]["gradient_norm"]
        c.check(g <= max(1e-10, tau * g0) and
                sc.close(g, row["gradient_norm"], 1e-10, 0),
                "step %d: |g| = %.3e <= %.1e |g_0| = %.3e (statistics.csv: "
                "%.3e)" % (step, g, tau, tau * g0, row["gradient_norm"]))


CASES = {"default_match": default_match, "indefinite": indefinite, "two_ranks": two_ranks,
         "near_incompressible": near_incompressible,
         "feasibility": feasibility}


def main():
    parser = sc.parser(__doc__)
    parser.add_argument("--scene", help="parameters/default.prm")
    parser.add_argument("--parameters", help="the parameters/ folder")
    parser.add_argument("--mpiexec")
    parser.add_argument("--case", choices=sorted(CASES), required=True)
    args = sc.parse(parser)
    c, args.work = sc.begin("rol_" + args.case, args)
    if args.parameters is None and args.scene:
        args.parameters = os.path.dirname(args.scene)
    if args.scene is None:
        args.scene = os.path.join(args.parameters, "default.prm")
    CASES[args.case](c, args)
    c.finish()


if __name__ == "__main__":
    main()
