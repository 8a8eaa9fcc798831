#!/usr/bin/python3
"""compare_tiny_scene: `vbe compare` on a tiny scene.

The default cantilever on the coarse 8 x 1 x 1 Q2 mesh, 4 steps of dt =
0.01 s, compared (vbe compare --variant ...) with the variants

  newton             Nonlinear solver/Backend=newton (Tolerance 1e-9)
  kinsol-linesearch  Backend=kinsol & KINSOL/Strategy=linesearch
  newton-loose       Nonlinear solver/Tolerance=1e-5
  fails              Nonlinear solver/Maximum iterations=1 &
                     Time/Minimum time step=0.009 (one Newton iteration
                     cannot reach 1e-9 |g_0|, and dt / 2 = 0.005 is below
                     the minimum time step, so step 1 fails at once)

against the reference run (Newton, Reference tolerance 1e-11). Checks

  * exit 0 although a variant failed; comparison.csv has the header of the
    documented columns and one row per variant plus the first row
    "reference"; comparison.md names every label, comparison_history.csv
    exists, comparison.png exists when /usr/bin/python3 has matplotlib;
  * the reference and the converged variants: success 1, converged_steps =
    planned_steps = 4, no failure text, and l2_error, max_probe_error,
    relative_energy_error >= 0 and below the bound of their tolerance tau:
        error <= N kappa_r (tau + tau_ref) U,   N = 4 steps, kappa_r = 10,
    U the largest probe displacement of the reference run (for the energy
    error U -> 1, it is already relative). This is the per-run bound of
    solver_common.py (each run ends within N tau kappa_r U of the exact
    discrete trajectory; the reference within N tau_ref kappa_r U); the
    mass-weighted L2 error is an RMS over the body, bounded by the largest
    pointwise error;
  * the failing variant: success 0, converged_steps < planned_steps, a
    non-empty failure reason that names the iteration limit, and no
    l2_error / relative_energy_error pretending to a measurement (< 0);
  * with --set "Mesh/Cell type=simplex" (compare_tiny_scene_simplex) the
    same on the mesh split into tetrahedra (P2);
  * a --variant without "label:" is bad input: exit 2, one line on stderr
    ("vbe: error: ..."), and nothing written; the same for Comparison/
    Variants set to a variant without a label.
"""

import os
import sys

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import solver_common as common  # noqa: E402
from solver_common import sc  # noqa: E402

N_STEPS = 4
TAU_REFERENCE = 1e-11   # Comparison/Reference tolerance (default)
KAPPA_R = 10.0
COLUMNS = ["label", "success", "converged_steps", "planned_steps", "retries",
           "wall_seconds", "repeats", "wall_seconds_max",
           "assembly_seconds", "linear_solve_seconds",
           "iterations", "iterations_per_step", "linear_iterations",
           "energy_evaluations", "jacobian_setups", "l2_error",
           "max_probe_error", "relative_energy_error", "failure"]
VARIANTS = (
    ("newton", 1e-9, "Nonlinear solver/Backend=newton"),
    ("kinsol-linesearch", 1e-9, "Nonlinear solver/Backend=kinsol & "
     "Nonlinear solver/KINSOL/Strategy=linesearch"),
    ("newton-loose", 1e-5, "Nonlinear solver/Tolerance=1e-5"),
    ("fails", None, "Nonlinear solver/Maximum iterations=1 & "
     "Time/Minimum time step=0.009"),
)


def check_bad_input(c, vbe, scene, work, label, extra):
    out = os.path.join(work, label)
    command = sc.vbe_command(vbe, "compare", scene, [
        common.COARSE_MESH, "Output/Directory=" + out], extra)
    result = sc.run(command, cwd=work)
    lines = [l for l in result.stderr.splitlines() if l.strip()]
    c.check(result.returncode == 2,
            "%s: vbe compare exited with %d, expected 2 (bad input)\n"
            "stderr: %s" % (label, result.returncode, result.stderr[-2000:]))
    c.check(len(lines) == 1 and lines[0].startswith("vbe: error:") and
            "label" in lines[0],
            "%s: expected one line 'vbe: error: ... label ...' on stderr, "
            "got: %r" % (label, result.stderr[-2000:]))
    c.check(not os.path.exists(out),
            "%s: bad input, but %s was created" % (label, out))
    print("%s: exit %d, stderr: %s" % (label, result.returncode,
                                       " | ".join(lines)), flush=True)


def main():
    args = common.arguments(__doc__, lambda p: p.add_argument(
        "--set", action="append", default=[],
        help="an override for every run (e.g. the cell type)"))
    c, work = sc.begin("compare_tiny_scene", args)
    out = os.path.join(work, "output")
    command = sc.vbe_command(
        args.vbe, "compare", args.scene,
        [common.COARSE_MESH, "Time/End time=%g" % (N_STEPS * 0.01),
         "Output/Directory=" + out] + args.set,
        [a for label, _, overrides in VARIANTS
         for a in ("--variant", "%s: %s" % (label, overrides))])
    result = sc.run(command, cwd=work)
    sc.require_success(c, result, "vbe compare")
    directory = os.path.join(out, "comparison")
    path = sc.require_file(c, os.path.join(directory, "comparison.csv"))
    with open(path) as f:
        header = f.readline().strip().split(",")
    c.check(header == COLUMNS, "comparison.csv columns %s, expected %s"
            % (header, COLUMNS))
    rows = sc.read_csv(path)
    labels = [r["label"] for r in rows]
    expected = ["reference"] + [v[0] for v in VARIANTS]
    if not c.check(labels == expected, "comparison.csv has rows %s, expected "
                   "%s" % (labels, expected)):
        c.finish()
    by_label = dict(zip(labels, rows))

    reference_probes = common.Run("reference", os.path.join(
        out, "comparison-runs", "reference"), None).load()
    U = reference_probes.displacement_scale()
    c.check(U > 0, "the reference run's probes did not move")
    tolerances = dict([("reference", TAU_REFERENCE)] +
                      [(v[0], v[1]) for v in VARIANTS])
    for label in expected:
        r = by_label[label]
        tau = tolerances[label]
        if tau is None:
            continue
        c.check(r["success"] == 1 and r["converged_steps"] == N_STEPS and
                r["planned_steps"] == N_STEPS,
                "%s: success %r, converged_steps %r, planned_steps %r; "
                "expected 1, %d, %d" % (label, r["success"],
                                        r["converged_steps"],
                                        r["planned_steps"], N_STEPS, N_STEPS))
        c.check(r["failure"] in ("", None),
                "%s: converged, but failure = %r" % (label, r["failure"]))
        bound = N_STEPS * KAPPA_R * (tau + TAU_REFERENCE)
        for key, scale in (("l2_error", U), ("max_probe_error", U),
                           ("relative_energy_error", 1.0)):
            value = r[key]
            c.check(sc.is_number(value) and 0 <= value <= bound * scale,
                    "%s: %s = %r, expected in [0, %.3g] (tolerance %g)"
                    % (label, key, value, bound * scale, tau))
        if label == "reference":
            for key in ("l2_error", "max_probe_error",
                        "relative_energy_error"):
                c.check(r[key] == 0, "reference: %s = %r, expected 0"
                        % (key, r[key]))
        print("%s: l2 %.3g m, probe %.3g m (bound %.3g m), energy %.3g "
              "(bound %.3g), iterations %d" %
              (label, r["l2_error"], r["max_probe_error"], bound * U,
               r["relative_energy_error"], bound, r["iterations"]),
              flush=True)

    fails = by_label["fails"]
    c.check(fails["success"] == 0,
            "fails: success = %r, expected 0" % fails["success"])
    c.check(fails["converged_steps"] < fails["planned_steps"],
            "fails: converged_steps %r, planned_steps %r"
            % (fails["converged_steps"], fails["planned_steps"]))
    reason = fails["failure"] if isinstance(fails["failure"], str) else ""
    c.check(reason.strip() != "" and "1 iterations" in reason,
            "fails: failure reason %r, expected one that names the "
            "iteration limit" % fails["failure"])
    for key in ("l2_error", "relative_energy_error"):
        c.check(isinstance(fails[key], float) and fails[key] < 0,
                "fails: %s = %r, expected a negative 'not measured' value"
                % (key, fails[key]))
    print("fails: %s (max_probe_error %r, iterations %r)"
          % (reason, fails["max_probe_error"], fails["iterations"]),
          flush=True)

    md = os.path.join(directory, "comparison.md")
    if c.check(os.path.isfile(md), "%s does not exist" % md):
        with open(md) as f:
            text = f.read()
        for label in expected:
            c.check("| %s |" % label in text,
                    "comparison.md has no row for %s" % label)
    c.check(os.path.isfile(os.path.join(directory, "comparison_history.csv")),
            "comparison_history.csv does not exist")
    if sc.has_module("matplotlib"):
        c.check(os.path.isfile(os.path.join(directory, "comparison.png")),
                "matplotlib is there, but comparison.png was not written")

    check_bad_input(c, args.vbe, args.scene, work, "bad-variant",
                    ["--variant", "Nonlinear solver/Backend=kinsol"])
    check_bad_input(c, args.vbe, args.scene, work, "bad-variants-entry",
                    ["--set", "Comparison/Variants=Nonlinear solver/"
                     "Backend=kinsol"])
    c.finish()


if __name__ == "__main__":
    main()
