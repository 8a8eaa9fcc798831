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
            r["returncode"], n["t_end"], n["steps"], r["error"][:200] or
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


def quasi_static_lines(results, root):
    """Markdown lines: for each quasi-static case, every integrator's
    steps, iterations, end elastic energy and end probe against
    backward_euler's."""
    L = ["| case | integrator | steps | it | retries | W_end [J] | "
         "W_end - backward_euler's | max abs probe difference [m] |",
         "|---|---|---|---|---|---|---|---|"]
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
            identical &= (dW == 0 and dP == 0 and
                          n["it"] == summary(ref)["it"])
            L.append("| %s | %s | %d | %d | %d | %.12g | %.3g | %.3g |" % (
                case, name, n["steps"], n["it"], n["retries"], W, dW, dP))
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
        L.append("A quasi-static scene has no inertia term, so every "
                 "integrator minimizes the same W - loads at each load step. "
                 "Measured: %s." % "; ".join(
                     "%s: %s" % (c, "identical (same iterations, W_end and "
                                 "probes to the bit)" if ok else
                                 "NOT identical (table)")
                     for c, ok in same))
        L.append("")
        L.extend(lines)
        L.append("")
    L.append("### Every failure, and why\n")
    L.append("Each case where an integrator fails, needs more dt halvings "
             "or 1.5 times the iterations while backward_euler passes; the "
             "numbers after the verdict are read from the run's "
             "statistics.csv, the explanation from its statistics.csv and "
             "iteration log.\n")
    any_listed = False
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
            L.append("- **%s / %s** — %s (%s). %s. %s" % (
                case, i, why, judge(r)[1], facts(r), explanation(case, i)))
    for case in CASES:
        ref = by.get((case, REFERENCE))
        if ref is not None and not judge(ref)[0]:
            any_listed = True
            L.append("- **%s / backward_euler fails** (%s): %s. The other "
                     "integrators are not compared with it." % (
                         case, judge(ref)[1], facts(ref)))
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
EXPLANATIONS = {}
NOTES = []


def explanation(case, integrator):
    return EXPLANATIONS.get((case, integrator),
                            "(not analysed yet: see the numbers above)")
