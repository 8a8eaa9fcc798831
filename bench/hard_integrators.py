"""The integrator dimension of bench/hard_cases (`--integrators`): every
case once per time integrator (doc/integrators.md) with backend newton and
material stable_neo_hookean (or the case's first allowed material), judged
by the matrix's pass criteria (hard_report.judge), written to
doc/results/robustness/integrators.json and to the section between the
markers below at the end of doc/robustness.md. Standard library only."""
import os
import re

import hard_report
from hard_report import CASES, MATERIALS, judge, energy_rises
from vbe_bench import replace_marked

INTEGRATORS = ("backward_euler", "bdf2", "newmark", "implicit_midpoint")
BACKEND = "newton"
MATERIAL = "stable_neo_hookean"
REFERENCE = "backward_euler"   # the matrix's integrator: its reference runs
BEGIN = "<!-- hard-integrators:begin -->"
END = "<!-- hard-integrators:end -->"
TITLE = "## Each integrator (newton, stable_neo_hookean)"
# statistics.csv columns kept in the JSON, besides the matrix's
KEEP = hard_report.KEEP + ("error_estimate", "rejections")


def material(case):
    """stable_neo_hookean where the case allows it, else its first one."""
    allowed = CASES[case].get("materials", MATERIALS)
    return MATERIAL if MATERIAL in allowed else allowed[0]


def scene_path(root, case):
    c = CASES[case]
    return os.path.join(root, c.get("dir", os.path.join("parameters", "hard")),
                        c["scene"])


def quasi_static(root, case):
    """Whether the case runs without inertia (the scene's `Quasi-static`,
    or the case's override of it)."""
    for s in CASES[case].get("sets", []):
        if s.startswith("Time/Quasi-static="):
            return s.split("=", 1)[1].strip() == "true"
    with open(scene_path(root, case)) as f:
        m = re.search(r"^\s*set\s+Quasi-static\s*=\s*(\w+)", f.read(), re.M)
    return bool(m) and m.group(1) == "true"


def wall(r):
    """The run's wall time: statistics.csv's, or the process time of a
    failed run (its statistics stop before the failed step)."""
    return (r["stats"][-1]["wall_seconds"] if r["stats"] and
            r["returncode"] == 0 else r["elapsed"])


def summary(r):
    """Numbers of one run: accepted steps, iterations, retries, wall time,
    E_end - E_0, the largest rise of E between steps, the energy scale."""
    s = r["stats"]
    steps = s[1:]
    rises, scale = energy_rises(s) if s else ([], 1.0)
    return {"steps": len(steps),
            "it": sum(int(x["newton_iterations"]) for x in steps),
            "retries": sum(int(x["retries"]) for x in steps),
            "wall": wall(r),
            "dE": s[-1]["total_energy"] - s[0]["total_energy"] if s else 0.0,
            "rise": max([x for _, x in rises] + [0.0]), "rises": len(rises),
            "scale": scale,
            "min_J": min(x["min_J"] for x in s) if s else float("nan"),
            "t_end": s[-1]["time"] if s else 0.0}


def set_references(results, matrix):
    """The references of the criteria that compare with newton (end energy
    of a load path, contact force, probes): backward_euler's run of these
    results, else newton's run in matrix.json (both are newton with
    backward Euler). Returns {case: 'integrators' | 'matrix' | None}."""
    for ref in (hard_report.REFERENCE_W, hard_report.REFERENCE_F,
                hard_report.REFERENCE_P):
        ref.clear()
    source = {}
    own = {r["case"]: r for r in results if r["integrator"] == REFERENCE}
    old = {r["case"]: r for r in matrix if r["backend"] == BACKEND
           and r["material"] == material(r["case"])}
    for case in CASES:
        r, source[case] = own.get(case), "integrators"
        if r is None or r["returncode"] != 0 or not r["stats"]:
            r, source[case] = old.get(case), "matrix"
        if r is None or r["returncode"] != 0 or not r["stats"]:
            source[case] = None
            continue
        kind, key = CASES[case]["kind"], (case, r["material"])
        if kind == "prescribed":
            hard_report.REFERENCE_W[key] = r["stats"][-1]["elastic_energy"]
        elif kind == "contact":
            hard_report.REFERENCE_F[key] = r["stats"][-1]["contact_force"]
        elif kind == "contact_balls" and hard_report.end_probes(r):
            hard_report.REFERENCE_P[key] = hard_report.end_probes(r)
        else:
            source[case] = None
    return source


def cell(r):
    ok, why = judge(r)
    n = summary(r)
    energy = ("E_end - E_0 %.3g J, max rise %.2g J (%.1e of scale)" % (
        n["dE"], n["rise"], n["rise"] / n["scale"]) if n["rises"] else
        "E_end - E_0 %.3g J, no rise" % n["dE"]) if r["stats"] else "no steps"
    return "%s<br>%d st, %d it, %d retr., %.1f s<br>%s<br>%s" % (
        "pass" if ok else "**FAIL**", n["steps"], n["it"], n["retries"],
        n["wall"], energy, why)


def worse(r, ref):
    """Why run r behaves worse than the backward Euler run ref that passes
    (empty: not worse): it fails, it needs more dt halvings, or 1.5 times
    its iterations."""
    if not judge(ref)[0]:
        return ""
    if not judge(r)[0]:
        return "fails"
    a, b = summary(r), summary(ref)
    if a["retries"] > b["retries"]:
        return "%d retries against %d" % (a["retries"], b["retries"])
    if a["it"] > 1.5 * max(b["it"], 1):
        return "%d iterations against %d" % (a["it"], b["it"])
    return ""


def facts(r):
    """What statistics.csv says about a run: where dt was halved, min J,
    the largest energy rises, how far it got."""
    s, n = r["stats"], summary(r)
    out = []
    if r["returncode"] != 0:
        out.append("exit %s at t = %.4g s after %d accepted steps (%s)" % (
            r["returncode"], n["t_end"], n["steps"], r["error"][:300] or
            "no report"))
    retried = [x for x in s[1:] if int(x["retries"])]
    if retried:
        out.append("halvings in %d steps (%s)" % (len(retried), ", ".join(
            "step %d to t = %.4g s: %d, dt %.3g" % (
                x["step"], x["time"], x["retries"], x["dt"])
            for x in retried[:6]) + (", ..." if len(retried) > 6 else "")))
    if s:
        out.append("min J %.3g, E_0 %.4g J, E_end %.4g J at t = %.4g s" % (
            n["min_J"], s[0]["total_energy"], s[-1]["total_energy"],
            n["t_end"]))
        rises = sorted(energy_rises(s)[0], key=lambda p: -p[1])[:3]
        if rises:
            out.append("largest rises of E: " + ", ".join(
                "%.3g J in step %d" % (x, k) for k, x in rises))
    return "; ".join(out)


def same_rows(r, ref):
    """Whether two runs' statistics agree in every kept column but the wall
    time, at every step."""
    if len(r["stats"]) != len(ref["stats"]):
        return False
    return all({k: v for k, v in a.items() if k != "wall_seconds"} ==
               {k: v for k, v in b.items() if k != "wall_seconds"}
               for a, b in zip(r["stats"], ref["stats"]))


def quasi_static_lines(results, root):
    """Markdown lines: for each quasi-static case, every integrator's
    steps, iterations, end elastic energy and end probe against
    backward_euler's, and whether all its statistics are the same."""
    L = ["| case | integrator | steps | it | retries | W_end [J] | "
         "W_end - backward_euler's | max abs probe difference [m] | "
         "statistics.csv as backward_euler's |",
         "|---|---|---|---|---|---|---|---|---|"]
    same = []
    for case in CASES:
        if not quasi_static(root, case):
            continue
        runs = {r["integrator"]: r for r in results if r["case"] == case}
        ref = runs.get(REFERENCE)
        if ref is None or not ref["stats"]:
            continue
        identical = True
        for name in INTEGRATORS:
            r = runs.get(name)
            if r is None or not r["stats"]:
                continue
            n = summary(r)
            W = r["stats"][-1]["elastic_energy"]
            dW = W - ref["stats"][-1]["elastic_energy"]
            P, Q = hard_report.end_probes(r), hard_report.end_probes(ref)
            dP = (max(abs(a - b) for p, q in zip(P, Q) for a, b in zip(p, q))
                  if P and Q else float("nan"))
            rows = same_rows(r, ref)
            identical &= (dW == 0 and dP == 0 and rows)
            L.append("| %s | %s | %d | %d | %d | %.12g | %.3g | %.3g | %s |"
                     % (case, name, n["steps"], n["it"], n["retries"], W, dW,
                        dP, "identical" if rows else "differs"))
        same.append((case, identical))
    return L, same


def write(data, root, directory, matrix):
    """Writes the section of doc/robustness.md from data (integrators.json:
    {'commands': [...], 'runs': [...]}); matrix: matrix.json's runs, for
    the references that backward_euler's own runs do not give."""
    results = data["runs"]
    source = set_references(results, matrix)
    by = {(r["case"], r["integrator"]): r for r in results}
    names = [i for i in INTEGRATORS if any(r["integrator"] == i
                                           for r in results)]
    L = [BEGIN, TITLE, ""]
    L.append(
        "Every case once per `Time / Integrator` (doc/integrators.md), with "
        "backend newton, the matrix's settings (quadrature-point projection, "
        "the certificate, the lowered `Minimum time step`, its timeouts) and "
        "material %s (the contact scenes of issue 24: their own "
        "neo_hookean), written by `bench/hard_cases --integrators` to "
        "`doc/results/robustness/integrators.json`. Pass criteria: those of "
        "the matrix (above); where they compare with newton's run (the end "
        "energy of a load path, a contact force, the balls' probes), the "
        "reference is this section's backward_euler run (newton, backward "
        "Euler: the matrix's configuration), so for the other integrators "
        "these criteria also measure how far their time discretization is "
        "from backward Euler's." % MATERIAL)
    L.append("")
    L.append("Cell: pass/FAIL, accepted steps, Newton iterations summed over "
             "them, dt halvings (retries), wall time (statistics.csv; a "
             "failed run: the process time), the total energy at the end "
             "against the start and its largest rise between two steps (of "
             "more than 1e-8 of the largest energy term, the scale), and the "
             "deciding measurement of the criterion.")
    L.append("")
    L.append("| case | " + " | ".join(names) + " |")
    L.append("|---" * (len(names) + 1) + "|")
    for case in CASES:
        if not any((case, i) in by for i in names):
            continue
        L.append("| %s%s | " % (case, " (quasi-static)" if quasi_static(
            root, case) else "") + " | ".join(
            cell(by[case, i]) if (case, i) in by else "—" for i in names)
            + " |")
    L.append("")
    for i in names:
        runs = [r for r in results if r["integrator"] == i]
        L.append("- %s: %d of %d pass, %d iterations, %d retries, %.1f s "
                 "of wall time." % (
            i, sum(1 for r in runs if judge(r)[0]), len(runs),
            sum(summary(r)["it"] for r in runs),
            sum(summary(r)["retries"] for r in runs),
            sum(summary(r)["wall"] for r in runs)))
    from_matrix = sorted(c for c, s in source.items() if s == "matrix"
                         and any(r["case"] == c for r in results))
    if from_matrix:
        L.append("- References from matrix.json (no passing backward_euler "
                 "run here): %s." % ", ".join(from_matrix))
    L.append("")
    L.append("Commands (VBE: the binary measured; runs one at a time, "
             "`Assembly threads` = 1, while another benchmark ran on the "
             "other core):\n")
    for c in data.get("commands", []):
        L.append("    " + c)
    L.append("")
    lines, same = quasi_static_lines(results, root)
    if same:
        L.append("### Quasi-static cases\n")
        ok = [c for c, o in same if o]
        bad = [c for c, o in same if not o]
        L.append("A quasi-static scene has no inertia term, so every "
                 "integrator minimizes the same W - loads at each load step. "
                 "Measured: %d of %d cases identical for every integrator "
                 "(every statistics.csv column kept in the JSON but the wall "
                 "time, at every step, and the end probes, to the bit)%s%s."
                 % (len(ok), len(same), ": " + ", ".join(ok) if ok else "",
                     "; NOT identical: " + ", ".join(bad) if bad else ""))
        L.append("")
        L.extend(lines)
        L.append("")
    L.append("### Every failure, and why\n")
    L.append("Each case where an integrator fails, needs more dt halvings "
             "or 1.5 times the iterations while backward_euler passes; the "
             "numbers after the verdict are read from the run's "
             "statistics.csv, the explanation from its files and the reruns "
             "named at the end of this section.\n")
    any_listed = False
    first = {}   # explanation -> the run it was written out for
    for case in CASES:
        ref = by.get((case, REFERENCE))
        for i in names:
            r = by.get((case, i))
            if i == REFERENCE or r is None or ref is None:
                continue
            why = worse(r, ref)
            if not why:
                continue
            any_listed = True
            text = explanation(case, i)
            if text in first:
                text = "The same cause as %s (above)." % first[text]
            else:
                first[text] = "%s / %s" % (case, i)
            L.append("- **%s / %s** — %s (%s). %s. %s" % (
                case, i, why, judge(r)[1], facts(r), text))
    for case in CASES:
        ref = by.get((case, REFERENCE))
        if ref is not None and not judge(ref)[0]:
            any_listed = True
            L.append("- **%s / backward_euler fails** (%s): %s. The other "
                     "integrators are not compared with it. %s" % (
                         case, judge(ref)[1], facts(ref),
                         EXPLANATIONS.get((case, REFERENCE), "")))
    if not any_listed:
        L.append("None.")
    L.append("")
    L.extend(NOTES)
    L.append(END)
    doc = os.path.join(root, "doc", "robustness.md")
    text = open(doc).read()
    if BEGIN not in text:
        with open(doc, "a") as f:
            f.write(("" if text.endswith("\n") else "\n") + "\n" + BEGIN +
                    "\n" + END + "\n")
    replace_marked(doc, BEGIN, END, L)
    n = len(results)
    print("wrote the integrators section of doc/robustness.md (%d of %d "
          "pass)" % (sum(1 for r in results if judge(r)[0]), n))


def keep_section(text):
    """The integrators section of a doc/robustness.md text (markers
    included), or '': hard_report.write rewrites the file and keeps it."""
    if BEGIN not in text or END not in text:
        return ""
    return BEGIN + text.split(BEGIN, 1)[1].split(END, 1)[0] + END + "\n"


# Why an integrator failed or behaved worse than backward Euler, written
# after reading the run's statistics.csv and iteration log (key: case,
# integrator).
# Where a number below is not in the table or in the line before it, it
# comes from the run's own files (statistics.csv, probes.csv, it.csv, the
# end frame solution-*.vtu) or from the run's command rerun by hand with
# `Output/Quiet=false` (its retry lines; the reruns repeat the runs'
# statistics row for row) or with the one change named.
RECOVER_BDF2 = (
    "Not a solver failure: every step converged without a retry, and the "
    "criterion W_end <= 1e-2 W_0 measures numerical dissipation. vbe's model "
    "has no physical damping, so the exact motion of an inverted start keeps "
    "its energy as vibration; backward Euler removes it (total energy at the "
    "end 8e-6 to 3e-3 of E_0), BDF2, second order and L-stable, damps the "
    "unresolved modes as strongly but the resolved ones far less, and keeps "
    "2.6 to 3.8% (inversion_mirror, inversion_point, random_start) and 31 "
    "to 32% (inversion_flat, inversion_near_flat) of E_0 at t_end, with "
    "W_end / W_0 = 0.018 to 0.06; the bodies are back at J > 0 (min J of "
    "the last step 0.71 to 1.00, inside the criterion's 0.5 to 1.5). It "
    "needs more iterations on four of the five starts (251 to 289 against "
    "189 to 248) and fewer on inversion_point (674 against 1061).")
RECOVER_CONSERVING = (
    "Not a solver failure: every step converged without a retry. Newmark "
    "(beta = 1/4) and the implicit midpoint rule are not L-stable "
    "(|R(infinity)| = 1) and conserve the energy of a linear system, and "
    "vbe's model has no physical damping: nothing takes the inverted "
    "start's elastic energy out, it keeps moving between W and the "
    "kinetic energy, and W_end / W_0 = 0.44 to 0.9 (16 for inversion_mirror "
    "/ newmark) is where the vibration happens to be at t_end. For W this "
    "far from quadratic (stable_neo_hookean at min J from -0.48 to -12: "
    "inverted, nonconvex) neither conserves the energy either: the energy "
    "error of a step has no sign and nothing damps it, so E_end / E_0 is "
    "0.95 to 1.8 (1.005 / 1.04 inversion_flat, 1.33 / 1.79 "
    "inversion_point, 1.14 / 0.95 random_start for newmark / midpoint) "
    "with single-step rises of up to 14% of the energy scale (table).")
MIRROR_NEWMARK = (
    "Every step converged without a retry; the missing dissipation and the "
    "energy error without sign of inversion_flat / newmark (below) apply, "
    "and more: on the exact mirror Newmark's energy grows "
    "without bound: E = 2.56e5 J at t = 0, 1.09e7 J (43 E_0) at t = 0.6 s, "
    "with min J down to -11.9 and rises of 1.8e6 to 4.0e6 J in each of "
    "the last three steps: an instability, not only a missing "
    "dissipation.")
MIRROR_MIDPOINT = (
    "An energy instability of the midpoint rule that ends in a failure. The "
    "rule conserves the energy of a quadratic W only; on the mirrored bar "
    "(stable_neo_hookean, inverted and nonconvex) the total energy rises "
    "from 2.56e5 J to 9.6e5 J by t = 0.29 s (min J -12.9), then by 12 "
    "orders of magnitude: 5.5e6 J (step 31), 1.2e9 J (step 35), 7.2e12 J "
    "(step 41), 9.9e17 J (step 48, min J -2.3e7). Nothing stops it: the "
    "midpoint's end-state test (J > 0 on the segment z -> 2 z - x_n) only "
    "applies where the material needs J > 0, and stable_neo_hookean is "
    "defined for J <= 0, so the extrapolation 2 z - x_n may invert the "
    "elements further at every step, and no numerical damping takes the "
    "energy error out. From step 42 all 14 failed attempts are 'no "
    "convergence in 100 iterations' with |g| from 5.2e6 to 7.2e12 N, until "
    "dt = 1.5e-4 s (the matrix's minimum). Backward Euler on the same "
    "start: 248 iterations, E_end 2.07 J.")
HUGE_DT_MIDPOINT = (
    "The bar starts at rest, straight, and at omega dt = 1.6 to 32 the "
    "lowest mode is not resolved: the midpoint's z sits near the static "
    "sag and its end state x_{n+1} = 2 z - x_n near twice the sag, a "
    "linear extrapolation of the node positions that the minimizer never "
    "evaluates. A bent bar's points move along arcs: at huge_dt_1 / step 1 "
    "the tip's u_z is -2.881 cm for the midpoint and -2.886 cm for Newmark "
    "(2.0 times the sag's -1.444 cm, backward Euler), but its axial u_x is "
    "-2.35e-4 m = 2.0 times the sag's -1.18e-4 m for the midpoint against "
    "-4.72e-4 m = 4.0 times for Newmark, whose x_{n+1} is itself a "
    "minimizer (an inextensible bar shortens with the square of the "
    "deflection). The extrapolated bar is stretched: its W is 1.2641 J "
    "against Newmark's 1.1298 J at the same deflection (gravity: -1.1296 "
    "against -1.1318 J), so E = +0.139 J after step 1 (the scale, the "
    "largest energy term, is 1.26 J). The midpoint's energy identity holds "
    "for a quadratic W only, and this geometric nonlinearity is the "
    "excess; as the rule is not L-stable, nothing damps it away and E "
    "rises again in later steps (dt 0.2: 0.152 J in step 5; dt 0.05: 0.073 "
    "J in step 36).")
HUGE_DT_NEWMARK = (
    "Newmark's end state is a minimizer of the true energy, so its energy "
    "error is small, but the scheme conserves E (it does not dissipate "
    "the unresolved bending mode: |R(infinity)| = 1), and E = 0 at the "
    "start leaves no room: for the geometrically nonlinear bar the error "
    "of a step is sometimes positive, +2.35e-3 J in step 1 at dt = 1 (W "
    "1.1298 J, gravity -1.1318 J, at twice the sag) and +4.9e-4 J in step "
    "6 at dt = 0.2, above the tolerance 1e-8 of the scale. The bar keeps "
    "vibrating about its sag (E_end -0.0317 and -5.6e-5 J against backward "
    "Euler's -0.2835 J, the sag at rest), and needs 18 and 93 iterations "
    "against 9 and 37 (no step starts near rest).")
HUGE_DT_005_NEWMARK = (
    "Passes (E never above E_0), but the bar keeps vibrating (E_end "
    "-0.00116 J against the sag's -0.2835 J: almost nothing dissipated), "
    "so no step starts near rest and each needs about 4 iterations; "
    "backward Euler's bar is at rest from t ~ 1 s and its last 15 steps "
    "need 0 or 1 iteration (|g_0| below the absolute tolerance 1e-6 N). "
    "19 rises of up to 1.2e-3 J: the energy error of the nonlinear bar "
    "(huge_dt_1 / newmark).")
HUGE_DT_005_BDF2 = (
    "Passes, with backward Euler's end state (E_end -0.283489 J). BDF2 "
    "damps the bending mode at omega dt = 1.6 much less than backward "
    "Euler: kinetic energy 2.3e-3 J at t = 0.5 s and 1.9e-5 J at t = 1 s "
    "against 3.4e-7 and 2.0e-12 J, so its steps start away from rest "
    "(|g_0| = 9.6e-3 N in step 39 against 9.8e-7 N in backward Euler's "
    "step 29, below the absolute tolerance 1e-6 N: 0 iterations) and take "
    "3 to 5 iterations each to the end, backward Euler's last 15 steps "
    "0 or 1.")
CONTRAST = (
    "Not a solver failure: the criterion compares the tip at t = 0.1 s with "
    "newton + klu's backward Euler tip at the same dt = 0.01 s "
    "(-0.0589163 m), and it is backward Euler that is far from the time "
    "step's limit. The tip at t = 0.1 s: backward Euler -0.058916 m, BDF2 "
    "-0.051183 m, Newmark -0.048809 m, midpoint -0.048807 m (the two "
    "second-order schemes without dissipation agree to 2.2e-6 m); with "
    "dt = 0.001 s (the run's command with `Time/Time step=0.001`, 100 "
    "steps) backward Euler gives -0.049593 m and the midpoint -0.048405 m. "
    "So at dt = 0.01 s backward Euler's time error is 0.0105 m (it falls to "
    "1.2e-3 m at dt/10, first order), Newmark's and the midpoint's 4e-4 m. "
    "Both contrast columns (cg + amg, gmres + ilu) give the same tips to "
    "2.2e-9 m: the linear solver is not involved.")
IMPACT_BDF2 = (
    "BDF2's predictor extrapolates from two states across the impact. Its "
    "first step is a backward Euler step (dt halved once, to 0.05 s, as "
    "backward Euler's) that lands the disc (F = 4842 N, KE 102.6 J); the "
    "second, with w = dt_n / dt_{n-1} = 2 (a0 = 5/3, a1 = -3, a2 = 4/3), "
    "has x_tilde = 1.8 x_n - 0.8 x_{n-1} - dt (-3 v_n + 4/3 v_{n-1}) / "
    "a0^2, in which v_{n-1} = -10 m/s is the fall before the impact: for "
    "the bottom node (x_n = -0.1 m, v_n = -2.0 m/s, x_{n-1} = 0) that is "
    "-0.18 + 0.264 = +0.084 m, a predictor 18 cm above the floor, where "
    "backward Euler's x_n + dt v_n is 0.2 m below it; and v_{n+1} = (a0 "
    "x_{n+1} + a1 x_n + a2 x_{n-1}) / dt again counts the fall. The disc "
    "leaves the floor in that step (bottom 3.4 cm above it at t = 0.15 s, "
    "KE 117.9 J against backward Euler's 0.54 J), the total energy rises "
    "from 117 J to 383 J (gravity's share as it climbs; 198 J in step 3) "
    "and the disc flies up to 1.38 m (t = 0.75 s): at t = 1 s it is in "
    "flight (F = 0). BDF2's formulas assume a smooth x(t); a velocity jump "
    "breaks them.")
IMPACT_NEWMARK = (
    "Newmark lands in step 1 at dt = 0.1 s without a retry (F = 11036 N). "
    "The impact is an acceleration a_1 = (x_1 - x_tilde) / (beta dt^2), "
    "for the bottom node (x_tilde = x_0 + dt v_0 + dt^2/4 g = -1.02 m, "
    "x_1 = -0.1 m) about +370 m/s^2, and Newmark keeps it: v_1 = v_0 + "
    "dt/2 (a_0 + a_1) = about +8 m/s (the trapezoidal rule reflects the "
    "velocity), and the next predictor x_1 + dt v_1 + dt^2/4 a_1 is about "
    "1.6 m above the start: after step 2 the bottom is at +1.41 m and KE "
    "is 8887 J (24 m/s), 5.8 times the initial 1531 J. Not L-stable: the "
    "barrier's stiff mode (contact time << dt) is not damped, and the "
    "impulse is applied again through a_1 instead of being absorbed. The "
    "disc is 17.6 m above the floor at t = 1 s (E 9346 J).")
IMPACT_MIDPOINT = (
    "The end-state test stops the landing. d_hat = 2.8e-4 m (1e-3 of the "
    "disc's bounding-box diagonal) and the disc falls at 10 m/s: z (the "
    "midpoint) is held by the barrier within d_hat of the floor, but "
    "x_{n+1} = 2 z - x_n goes on through it unless the half step's motion "
    "fits inside the barrier, i.e. dt ~ d_hat / v ~ 3e-5 s and less. All "
    "9 retries are 'the end state 2 z - x_n leaves the feasible set'; dt "
    "goes 0.1 -> 6.25e-3 s (step 1), 3.1e-3 s (step 2), and the matrix's "
    "minimum 1.5e-3 s stops step 3 with the disc 5.8 mm above the floor. "
    "With `Time/Minimum time step=1e-7` (and End time 0.03 s) the landing "
    "goes through: 292 steps and 297 end-state retries for the first "
    "0.03 s, dt down to 1.1e-7 s, the contact force jumping between 0 and "
    "4.9e6 N from step to step (the barrier's stiff mode undamped) and E "
    "rising from 1531 J to 1565 to 1606 J, where backward Euler loses 1413 "
    "J in its first step.")
SQUEEZE_ITERATIONS = (
    "Same end state (the force within 0.4% of backward Euler's, E_end "
    "equal to 6 digits), "
    "more Newton iterations in the squeezed phase (last 10 steps: BDF2 21 "
    "to 41, Newmark 22 to 49, backward Euler 3 to 41 per step). Quasi-"
    "static loading by moving plates: backward Euler's predictor x_n + dt "
    "v_n follows the plates (contact nodes at 0.00996 m/s at t = 2 s, the "
    "plates' 0.01 m/s). Newmark does not damp the barrier's stiff mode, "
    "and its line search is cut at the plates 170 times (backward Euler "
    "and BDF2: 0); for BDF2 the extra iterations were not analysed "
    "further.")
SQUEEZE_MIDPOINT = (
    "Mostly a reporting bug (findings below): for the midpoint, "
    "statistics.csv measures the end state x_{n+1} against the obstacles "
    "at t_n + dt/2, where the last attempt left them, not at t_{n+1}. The "
    "end frame (solution-00100.vtu) against the plates at t = 2 s: min "
    "distance 1.91e-5 m; against the plates at t = 1.99 s: 1.191e-4 m, "
    "exactly the 1.19126e-4 m of statistics.csv's last row (backward "
    "Euler: 6.776e-5 m in its frame at t = 2 s and in statistics.csv). So "
    "the reported 4636 N is the barrier "
    "force at the wrong distance. Even at the right time the midpoint's "
    "end state would not match: it is not in equilibrium with the plates "
    "(z is), its contact nodes oscillate from step to step (|v_y| up to "
    "0.1075 m/s at t = 2 s against the plates' 0.01 m/s: the barrier's "
    "stiff mode, undamped), and it needs 1390 iterations against 591 "
    "(115 line-search cuts at the plates).")
BALL_DROP = (
    "Not a solver failure: the criterion compares the contact force at "
    "t = 0.3 s, where backward Euler's ball is in its second landing "
    "(contact 0.100 to 0.184 s, then from 0.288 s); the less dissipative "
    "schemes lose less energy in the first landing (E_end: backward Euler "
    "-1.49 J, BDF2 -0.16 J, Newmark +0.22 J, midpoint +0.17 J, E_0 = 0), "
    "the ball bounces higher and at t = 0.3 s is still in flight, 4.1 cm "
    "(BDF2), 4.7 cm (Newmark) and 4.5 cm (midpoint) above the floor "
    "(F = 0). The scene is an undamped elastic ball: the bounce itself is "
    "no error.")
BALL_DROP_MIDPOINT = (
    BALL_DROP + " The midpoint also needs 32 retries in the first landing "
    "(all 29 retries of the rerun to t = 0.11 s are the end-state test), "
    "dt down to 6.25e-5 s, touches the floor in 7 short phases between "
    "t = 0.10 and 0.17 s (the end state bouncing in and out of d_hat) and "
    "has energy rises of up to 1.42 J.")
TWO_BALLS = (
    "Not a solver failure: every step converged, nothing penetrated and "
    "momentum_x stays 3.0792 kg m/s (the criterion's 1e-6 holds); the "
    "probes differ from backward Euler's because the collision dissipates "
    "less: of the 3.08 J kinetic energy backward Euler loses 1.37 J while "
    "the balls touch, BDF2 0.78 J and Newmark 0.22 J, so the balls part "
    "faster (the scene header: 'backward Euler takes energy out while "
    "they touch').")
TWO_BALLS_MIDPOINT = (
    "The end-state test: from step 15, as the balls close in (within d_hat "
    "from step 17), every retry (14 of 14) is 'the end state 2 z - x_n "
    "leaves the feasible "
    "set', the barrier holds z apart but x_{n+1} = 2 z - x_n crosses the "
    "other ball's surface unless the half step fits inside d_hat; dt goes "
    "down to 7.8e-5 s and the matrix's minimum 7.5e-5 s stops step 22 at "
    "t = 0.073 s.")
STACK_NEWMARK = (
    "Newmark's energy grows without bound. In contact (steps 1 to 34) "
    "the total energy rises from 0 to 0.6 J (t = 0.2 s) and 4.6 J (t = 0.34 "
    "s): the blocks bounce on the barrier, whose stiff mode Newmark does "
    "not damp (backward Euler: at rest, E_end -0.034 J); from t = 0.35 to "
    "0.56 s nothing touches (min distance 4.8 mm to 8 cm, the floor's "
    "included) and the energy still jumps, 220 J in step 43, 1545 J in "
    "step 46, 2.65e4 J at t = 1 s (kinetic energy 1.5e3 to 5.7e3 J from "
    "step 46 to 58): the trapezoidal rule conserves energy for "
    "quadratic W only, and for these large motions its energy error is "
    "not bounded by any damping. 62 retries, all 'no convergence in 50 "
    "iterations'; at t = 1 s nothing rests on the floor (0 N).")
STACK_MIDPOINT = (
    "The end state lands deep in the barrier: in step 3 the blocks' end "
    "state 2 z - x_n is at d = 3.1e-5 m (the gaps at rest: 3.4e-4 m) "
    "with barrier energy 28.5 J, after a kinetic energy of 0.018 J; the "
    "barrier is evaluated at z, not at the end state, and the end-state "
    "test only asks for d > 0. The blocks are kicked (KE 0.50 J in step 4) "
    "and bounce for the rest of the run: 213 retries, 212 of the 216 in "
    "the rerun the end-state test and 4 'no convergence', dt down to the "
    "minimum 1.5e-4 s, which stops step 231 at t = 0.78 s.")
STIFF_BALL_MIDPOINT = (
    "Passes, but with 226 retries and 6 times backward Euler's wall time. "
    "The same two effects as contact_block_stack / implicit_midpoint: the "
    "end-state test (13 of the 13 retries in the rerun to t = 0.17 s) and "
    "an end state deep in the barrier: step 8 ends at d = 2.2e-4 m with "
    "barrier energy 15.8 J after a kinetic energy of 0.29 J (the largest "
    "rise, 15.7 J), the next step leaves the barrier again; the ball keeps "
    "bouncing (E_end +1.97 J against backward Euler's -0.298 J at rest).")
RAMP_NEWMARK = (
    "Newmark's initial acceleration carries the barrier's force. The block "
    "starts 0.5 mm above the ramp, inside d_hat = 1 mm (barrier energy "
    "27.08 J at t = 0); a_0 = M^-1 f(x_0) includes that force, and the "
    "first predictor x_0 + dt^2/4 a_0 moves the block's surface far: the "
    "incremental potential at the start of the first attempt is 9.37e7 J "
    "at dt = 0.005 s, divided by 4 at each halving (the inertia term "
    "dt^2/8 |a_0|_M^2), 5744 J at dt = 3.9e-5 s. The first 7 attempts "
    "fail ('no convergence in 50 iterations'); the step accepted at dt = "
    "3.9e-5 s ends with KE 4043 J. Later steps take 1e-5 s and 13 s of "
    "wall time each, min J falls to 1e-4, and step 30 (t = 2.3e-4 s) "
    "fails at the minimum time step (|g| = 7.9e8 N). Backward Euler has "
    "the same force but no acceleration history: it takes the barrier's "
    "27 J out in its first step.")
RAMP_MIDPOINT = (
    "The block leaves the barrier in step 1 (the barrier's initial 27 J is "
    "released; E = 0.037 J), flies up to 7.5 mm and lands undamped at "
    "t = 0.085 s: step 17's end state 2 z - x_n is at d = 2.5e-4 m (d_hat "
    "1 mm) with barrier energy 14.56 J (E 0.037 -> 14.58 J), z converged "
    "(|g| 1.7e-9 N) and the end-state test only asks for d > 0. Step 18 "
    "starts at |g| = 2.7e4 N and its first 12 attempts fail (50 "
    "iterations each), down to dt = 1.2e-6 s; the block is shot off (KE "
    "12.8 J), and the run continues in steps of 1e-6 to 1e-4 s (retries: "
    "'no convergence' and the end-state test) until the 400 s limit at "
    "t = 0.363 s.")
MAT_TWIST_MIDPOINT = (
    "The end-state test with self contact: from t = 1.14 s on (the mat "
    "buckles from about 0.75 s and folds onto itself, the scene's header), "
    "x_{n+1} = 2 z - x_n crosses the mat's own surface unless "
    "the step is short (16 of the 16 retries in the rerun to t = 1.15 s "
    "are the end-state test); dt falls from 0.025 s to 1e-4 s and stays "
    "there (1148 retries, 1189 steps), and the 400 s limit stops the run "
    "at t = 1.709 s. Newmark passes this scene (1859 iterations, E_end "
    "277 J against 222 J).")
ROD_TWIST = (
    "Backward Euler itself does not finish in 400 s (it did not in the "
    "matrix either): dt = 0.02 s fails almost every step and is halved to "
    "0.01 s. BDF2 gets to t = 3.07 s in the same time. Newmark's energy "
    "grows (25200 J at t = 1.19 s against backward Euler's 3.6 J at "
    "t = 3.97 s) until step 181 fails at the minimum time step ('no "
    "convergence in 50 iterations', |g| = 3.0e8 N); the midpoint stops at "
    "t = 0.94 s (step 70) on the end-state test (the rerun's 44 retries: "
    "14 end state, 30 no convergence).")
EXPLANATIONS = {("huge_dt_0.05", "bdf2"): HUGE_DT_005_BDF2,
                ("huge_dt_0.05", "newmark"): HUGE_DT_005_NEWMARK,
                ("huge_dt_0.05", "implicit_midpoint"): HUGE_DT_MIDPOINT,
                ("huge_dt_0.2", "newmark"): HUGE_DT_NEWMARK,
                ("huge_dt_0.2", "implicit_midpoint"): HUGE_DT_MIDPOINT,
                ("huge_dt_1", "newmark"): HUGE_DT_NEWMARK,
                ("huge_dt_1", "implicit_midpoint"): HUGE_DT_MIDPOINT,
                ("inversion_mirror", "newmark"): MIRROR_NEWMARK,
                ("inversion_mirror", "implicit_midpoint"): MIRROR_MIDPOINT,
                ("contact_impact", "bdf2"): IMPACT_BDF2,
                ("contact_impact", "newmark"): IMPACT_NEWMARK,
                ("contact_impact", "implicit_midpoint"): IMPACT_MIDPOINT,
                ("contact_squeeze", "bdf2"): SQUEEZE_ITERATIONS,
                ("contact_squeeze", "newmark"): SQUEEZE_ITERATIONS,
                ("contact_squeeze", "implicit_midpoint"): SQUEEZE_MIDPOINT,
                ("contact_ball_drop_0.3", "bdf2"): BALL_DROP,
                ("contact_ball_drop_0.3", "newmark"): BALL_DROP,
                ("contact_ball_drop_0.3", "implicit_midpoint"):
                    BALL_DROP_MIDPOINT,
                ("contact_two_balls", "bdf2"): TWO_BALLS,
                ("contact_two_balls", "newmark"): TWO_BALLS,
                ("contact_two_balls", "implicit_midpoint"): TWO_BALLS_MIDPOINT,
                ("contact_block_stack", "newmark"): STACK_NEWMARK,
                ("contact_block_stack", "implicit_midpoint"): STACK_MIDPOINT,
                ("contact_stiff_ball", "implicit_midpoint"):
                    STIFF_BALL_MIDPOINT,
                ("contact_friction_ramp", "newmark"): RAMP_NEWMARK,
                ("contact_friction_ramp", "implicit_midpoint"): RAMP_MIDPOINT,
                ("contact_mat_twist", "implicit_midpoint"): MAT_TWIST_MIDPOINT,
                ("contact_rod_twist", "backward_euler"): ROD_TWIST}
for case in ("inversion_mirror", "inversion_flat", "inversion_point",
             "inversion_near_flat", "random_start"):
    EXPLANATIONS[case, "bdf2"] = RECOVER_BDF2
    for name in ("newmark", "implicit_midpoint"):
        EXPLANATIONS.setdefault((case, name), RECOVER_CONSERVING)
for case in ("contrast_cg_amg", "contrast_gmres_ilu"):
    for name in ("bdf2", "newmark", "implicit_midpoint"):
        EXPLANATIONS[case, name] = CONTRAST
NOTES = """### What the table shows

Pass counts: backward_euler 23 of 24 (contact_rod_twist does not finish
in 400 s, as in the matrix), bdf2 13, newmark 9, implicit_midpoint 6. The
five quasi-static cases are the same run for every integrator. Many of the
matrix's criteria were written for backward Euler and measure its
numerical dissipation, or compare with its run at the same dt; so the
failures are of two kinds.

- **The criterion measures backward Euler's dissipation or time error,
  not a failure** (every step converged, nothing penetrated): the five
  recovery cases for bdf2 (W_end / W_0 = 0.018 to 0.06 against <= 1e-2;
  vbe's model has no physical damping) and for newmark and the midpoint
  except inversion_mirror; contrast_cg_amg and contrast_gmres_ilu for all
  three (backward Euler's tip is 0.0105 m from the converged one, theirs
  4e-4 m (Newmark, midpoint) and 2.3e-3 m (BDF2)); contact_ball_drop_0.3
  for all three and contact_two_balls for bdf2 and newmark (less dissipation: a
  higher bounce, faster parting balls); huge_dt_0.2 and huge_dt_1 for
  newmark (an energy error of +4.9e-4 and +2.4e-3 J above E_0 = 0 for a
  scheme that conserves, not dissipates, the energy).
- **Real weaknesses of the schemes on these cases**: BDF2's two-state
  formulas across an impact (contact_impact: the disc is thrown 1.38 m
  up); Newmark's energy growth on strongly nonlinear motion
  (inversion_mirror 43 E_0, contact_block_stack 2.65e4 J from 0,
  contact_rod_twist) and its acceleration memory of an impact
  (contact_impact: 5.8 times the initial kinetic energy) or of the
  barrier force at t = 0
  (contact_friction_ramp); the midpoint's extrapolated end state: its
  feasibility test makes every landing need dt ~ d_hat / v
  (contact_impact, contact_two_balls, contact_block_stack, contact_mat_twist
  and 226 retries on contact_stiff_ball), a feasible end state can sit
  deep in the barrier and inject energy (14.6 to 28.5 J where the
  kinetic energy was 0.02 to 0.3 J), and on an inverted material defined
  for J <= 0 nothing bounds it (inversion_mirror: 9.9e17 J, then no
  convergence); its energy error on the geometrically nonlinear bar at
  huge dt (huge_dt, +0.14 J of a 1.26 J scale).

Apart from contact_impact, BDF2 passes every case whose criterion does
not measure backward Euler's dissipation or time error: huge_dt at all
three dt and the contact scenes contact_squeeze, contact_block_stack,
contact_stiff_ball, contact_friction_ramp and contact_mat_twist, often
with fewer iterations (contact_mat_twist 1650 against 2061, 35 s against
68 s; inversion_point 674 against 1061). Newmark passes huge_dt_0.05,
contact_squeeze, contact_stiff_ball and contact_mat_twist, the midpoint
contact_stiff_ball (with 226 retries), besides the quasi-static cases.

### Findings (integrators)

1. **The midpoint's statistics measure the end state against the
   obstacles at t_n + dt/2** (reporting bug). `TimeIntegrator::begin_attempt`
   sets every timed term to the time of the unknown (t_n + dt/2 for the
   midpoint) and nothing sets them to t_{n+1} before `Simulation::measure`,
   so `ContactTerm::measure` (min_distance, contact_force) and the barrier
   energy in total_energy are those of x_{n+1} = 2 z - x_n against the
   obstacles half a step back; time-dependent loads' load_energy
   presumably too (not measured). contact_squeeze / implicit_midpoint
   (run folder `<work>/integrators/implicit_midpoint/contact_squeeze`,
   command in integrators.json): statistics.csv's last row has
   min_distance 1.19126e-4 m and contact_force 4636 N; its frame at t = 2 s
   gives 1.191e-4 m against the plates at t = 1.99 s and 1.91e-5 m against
   the plates at t = 2 s. With a fixed obstacle (the floors) the rows are
   right. Related and documented (doc/integrators.md): the end-state
   feasibility test uses the obstacles at t_n + dt/2 as well.
2. **The midpoint's end-state test asks for feasibility only**
   (weakness): an end state at d > 0 deep in the barrier passes, and its
   barrier energy was never part of the minimization over z
   (contact_friction_ramp step 17: 14.56 J; contact_stiff_ball step 8:
   15.8 J; contact_block_stack step 3: 28.5 J). And a landing needs
   x_{n+1} - z = z - x_n to fit inside d_hat: contact_impact lands only
   with dt down to 1.1e-7 s (d_hat = 2.8e-4 m at 10 m/s; 292 steps and
   297 end-state retries for 0.03 s).
3. **Newmark's a_0 includes the barrier's force of a start inside d_hat**
   (weakness): contact_friction_ramp starts its block 0.5 mm above the
   ramp (d_hat = 1 mm, 27 J of barrier energy); the first attempt's
   incremental potential is 9.37e7 J at dt = 0.005 s and the run never
   recovers (7 halvings in step 1, min J 1e-4, failure at t = 2.3e-4 s).
4. **The matrix's criteria encode backward Euler** (bench): `recover`
   (W_end <= 1e-2 W_0), `bounded` (E <= E_0 at every step) and the
   references taken from newton's backward Euler run at the same dt
   (contrast's klu tip, contact forces, probes) cannot be met by a scheme
   without dissipation, or only by backward Euler's time error. The
   section applies them unchanged, as asked; a fair test of the
   second-order schemes would compare with a converged (small dt)
   reference and check energy conservation instead of decay.

Retry reasons, the end-state numbers and the extra runs above come from
the runs' files and from reruns by hand (one at a time, `Assembly
threads` = 1): the run's command from integrators.json with
`Output/Quiet=false` (the runs of this section were quiet; bench/hard_cases
now runs the integrator runs with `Quiet = false` and keeps their output in
`<run>/output.txt`), shortened by `Time/End time` where the trouble starts
early (contact_ball_drop_0.3 0.11 s, contact_stiff_ball 0.17 s,
contact_mat_twist 1.15 s, contact_friction_ramp 0.08501 s); every rerun
repeats its run's statistics.csv row for row up to its end time.
contrast_cg_amg with `Time/Time step=0.001` for backward_euler and
implicit_midpoint; contact_impact / implicit_midpoint with
`Time/Minimum time step=1e-7` and `Time/End time=0.03`. The 96 runs took
3108 s one at a time (another benchmark on the other core, load average
about 3), contact_rod_twist 400 s per integrator but the midpoint's.

The binary measured (`<vbe>`) dates from 2026-12-17 15:36 UTC, just after
commit 7447698 (the integrators, 15:35 UTC); its statistics.csv has no
integrator_fallback column, so it predates commit 6d33538 (the midpoint
falls back to a backward Euler step where its end state would cross, and
CCD of the prescribed motion), which targets the midpoint's end-state
failures above: rerun this section with a newer build to see its effect.
""".splitlines()


def explanation(case, integrator):
    return EXPLANATIONS.get((case, integrator),
                            "(not analysed yet: see the numbers above)")
