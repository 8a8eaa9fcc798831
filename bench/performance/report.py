#!/usr/bin/python3
"""Writes doc/performance.md and doc/performance.png from the JSON that
bench/performance/run.py measured.

    /usr/bin/python3 bench/performance/report.py RESULTS.json DOC_DIR "machine"
"""
import json
import math
import os
import sys


def fmt(x, digits=3):
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "—"
    return f"{x:.{digits}g}"


def target_lines(find, cases):
    """The target table: vbe against FEniCSx on equal cores (issue 28), one
    core against one and two against two."""
    lines = ["## Targets (equal cores)", "",
             "vbe's time over FEniCSx CG+GAMG's, each on the same cores: one "
             "core (vbe one rank of one thread, FEniCSx one rank) and two "
             "(vbe `mpirun -np 2`, one thread per rank, its recommended way; "
             "and vbe's default single process, one rank of two assembly "
             "threads; FEniCSx `mpirun -np 2`). Target: <= 0.5 on two cores.",
             "",
             "| dofs | degree | 1 core: vbe / FEniCSx | 2 cores: vbe np2 / FEniCSx np2 | "
             "2 cores: vbe 1 rank x 2 threads / FEniCSx np2 | vbe np2 s/step | "
             "FEniCSx np2 s/step | vbe np2 / np1 x 1 thread | FEniCSx np2 / np1 |",
             "|---|---|---|---|---|---|---|---|---|"]
    for d, n, k in cases:
        threads = find("vbe default (auto)", k, d)
        one = find("vbe default, 1 thread", k, d)
        two = find("vbe default (auto)", k, d, 2)
        peer_one = find("FEniCSx cg+gamg", k, d)
        peer_two = find("FEniCSx cg+gamg", k, d, 2)

        def over(a, b):
            return a["seconds_per_step"] / b["seconds_per_step"] if a and b else None

        lines.append(f"| {n:,} | Q{d} | {fmt(over(one, peer_one), 2)} | "
                     f"{fmt(over(two, peer_two), 2)} | {fmt(over(threads, peer_two), 2)} | "
                     f"{fmt(two and two['seconds_per_step'])} | "
                     f"{fmt(peer_two and peer_two['seconds_per_step'])} | "
                     f"{fmt(over(one, two), 2)} | {fmt(over(peer_one, peer_two), 2)} |")
    lines += ["", "The np 1 runs are unpinned: one process runs at the speed of "
              "whichever core it lands on, and this machine's two cores need not be "
              "equally fast. [scaling.md](scaling.md) (`bench/performance/scaling.py`) "
              "measures two ranks against one rank pinned to each core; "
              "[equal_cores.md](equal_cores.md) (`bench/performance/equal_cores.py`) "
              "the same comparison with every step counted, under a strict and a "
              "loose stopping test.", ""]
    return lines


def matrix_free_section(doc):
    """The matrix-free targets from the last bench/matrix_free/run.py."""
    path = os.path.join(doc, "results", "matrix_free.json")
    if not os.path.exists(path):
        return []
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(
        os.path.abspath(__file__))), "matrix_free"))
    import run as matrix_free_run  # bench/matrix_free/run.py
    with open(path) as f:
        results = json.load(f)
    return (["## Matrix-free Newton, Q2 (targets)", "",
             "From `/usr/bin/python3 bench/matrix_free/run.py` "
             "([matrix_free.md](matrix_free.md): the tables, the tangent's "
             "throughput Q2-Q4 and FEniCSx at Q2); vbe on two ranks of one "
             "thread, 3 steps of the bench cantilever at |g| <= 1e-8 |g_0| "
             "(the Q3 and Q4 line: the cantilever brought to rest in one step, "
             "its section in matrix_free.md).",
             ""] + matrix_free_run.target_lines(results) + [""])


def main():
    path, doc, machine = sys.argv[1], sys.argv[2], sys.argv[3]
    with open(path) as f:
        results = json.load(f)
    ok = [r for r in results if r.get("rc") == 0]

    def find(label, k, degree, ranks=1):
        for r in ok:
            if (r["label"], r["k"], r["degree"], r["ranks"]) == (label, k, degree, ranks):
                return r
        return None

    cases = sorted({(r["degree"], r["dofs"], r["k"]) for r in results})
    labels = []
    for r in results:
        if r["label"] not in labels:
            labels.append(r["label"])
    lines = ["# Performance: vbe against FEniCSx", "",
             "Made by `/usr/bin/python3 bench/performance/run.py` on "
             f"{machine}, OpenBLAS (serial). The bench cantilever "
             "(`bench/performance/cantilever.prm`; FEniCSx: "
             "`bench/performance/fenicsx_cantilever.py`, the same energy, mesh, "
             "quadrature, consistent mass, predictor and stopping test "
             "|g| <= 1e-8 |g_0|): 1 x 0.2 x 0.2 m, 5k x k x k hexahedra, "
             "compressible Neo-Hookean E = 1e6 Pa, nu = 0.3, rho = 1000 kg/m^3, "
             "gravity, dt = 0.01 s, 3 steps, runs interleaved in one session. "
             "Seconds per step are the mean of steps 2 and 3 for both codes "
             "(the steady state of a long run: step 1 also holds vbe's first "
             "AMG hierarchy or factorization and FEniCSx's first-time setup; "
             "FEniCSx's forms are compiled before any measurement); each is "
             "the fastest of the interleaved rounds, because wall times on "
             "this machine vary by tens of percent between identical runs. "
             "Wall times of this machine.", ""]
    for degree in sorted({c[0] for c in cases}):
        lines += [f"## Q{degree}: seconds per step (Newton iterations in 3 steps)", ""]
        header = "| dofs | " + " | ".join(labels) + " |"
        lines += [header, "|" + "---|" * (len(labels) + 1)]
        for d, n, k in cases:
            if d != degree:
                continue
            cells = []
            for label in labels:
                entries = []
                for ranks in (1, 2):
                    r = find(label, k, degree, ranks)
                    if r:
                        entries.append(f"{fmt(r['seconds_per_step'])} ({r['newton']})"
                                       + (" np2" if ranks == 2 else ""))
                failed = [x for x in results if (x["label"], x["k"], x["degree"]) ==
                          (label, k, degree) and x.get("rc") != 0]
                if failed:
                    entries.append("failed")
                cells.append("<br>".join(entries) if entries else "")
            lines.append(f"| {n:,} | " + " | ".join(cells) + " |")
        lines.append("")

    lines += target_lines(find, cases)

    lines += ["## Where vbe's time goes (seconds per Newton iteration, one rank)", "",
              "| run | dofs | Newton its | CG its / Newton it | assembly | linear setup (factorization / AMG) | linear solve | line search | output (whole run) | peak RSS MB | bytes / dof |",
              "|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in ok:
        if not r["label"].startswith("vbe") or r["ranks"] != 1:
            continue
        p = r["per_iteration"]
        lines.append(f"| {r['label']} Q{r['degree']} | {r['dofs']:,} | {r['newton']} | "
                     f"{fmt(r['linear'] / max(r['newton'], 1), 3)} | {fmt(p['assembly'])} | "
                     f"{fmt(p['linear setup'])} | {fmt(p['linear solve'])} | {fmt(p['line search'])} | {fmt(r['output'])} | "
                     f"{fmt(r['peak_rss_mb'], 4)} | {fmt(r['peak_rss_mb'] * 2**20 / r['dofs'], 3)} |")
    lines.append("")

    # Computed readings, so that the words cannot drift from the numbers.
    lines += ["## Reading (computed from the tables above)", ""]
    for degree in sorted({c[0] for c in cases}):
        auto_rows = sorted((r["dofs"], r) for r in ok if r["label"] == "vbe default (auto)"
                           and r["degree"] == degree and r["ranks"] == 1)
        mumps_rows = {r["dofs"]: r for r in ok if r["label"] == "vbe mumps"
                      and r["degree"] == degree}
        faster = [n for n, r in auto_rows if n in mumps_rows and
                  r["seconds_per_step"] < mumps_rows[n]["seconds_per_step"]]
        if faster:
            lines.append(f"- Q{degree}: the default (CG + AMG above 1000 dofs) is faster "
                         f"than MUMPS at {len(faster)} of {len([n for n, _ in auto_rows if n in mumps_rows])} "
                         f"sizes where both ran, from {min(faster):,} dofs.")
        quality_rows = sorted((r["dofs"], r) for r in ok if r["label"].startswith("vbe cg+amg, fixed")
                              and r["degree"] == degree)
        for what, rows in (("with the defaults (Eisenstat-Walker tolerances, "
                            "reused hierarchy)", auto_rows),
                           ("at a fixed 1e-8 with a fresh hierarchy (the AMG "
                            "quality alone)", quality_rows)):
            its = [(n, r["linear"] / max(r["newton"], 1)) for n, r in rows if n >= 9000]
            if len(its) >= 2:
                spread = max(i for _, i in its) / min(i for _, i in its)
                lines.append(f"- Q{degree}: CG iterations per Newton iteration {what} from "
                             f"{its[0][0]:,} to {its[-1][0]:,} dofs: "
                             + ", ".join(f"{i:.1f}" for _, i in its)
                             + f" (largest / smallest = {spread:.2f}; flat within 30% "
                             + ("holds" if spread <= 1.3 else "does not hold") + ").")
        if auto_rows:
            n, r = auto_rows[-1]
            lines.append(f"- Q{degree}: at {n:,} dofs the default run peaks at "
                         f"{r['peak_rss_mb']:.0f} MB, {r['peak_rss_mb'] * 2**20 / n:.0f} bytes per dof.")
    lines.append("")
    lines += matrix_free_section(doc)
    lines += ["## Same answer", "",
              "Tip displacement u_z at (1, 0.1, 0.1) after 3 steps; the "
              "difference is relative to FEniCSx cg+gamg.", "",
              "| dofs | degree | vbe default | FEniCSx | relative difference |",
              "|---|---|---|---|---|"]
    for d, n, k in cases:
        v = find("vbe default (auto)", k, d)
        f = find("FEniCSx cg+gamg", k, d)
        if v and f:
            rel = abs(v["tip"][2] - f["tip"][2]) / abs(f["tip"][2])
            lines.append(f"| {n:,} | Q{d} | {v['tip'][2]:.10e} | {f['tip'][2]:.10e} | {rel:.1e} |")
    lines.append("")
    failures = [r for r in results if r.get("rc") != 0]
    if failures:
        lines += ["## Runs that failed", ""]
        for r in failures:
            lines.append(f"- {r['label']} Q{r['degree']} {r['dofs']:,} dofs np{r['ranks']}: "
                         f"exit {r['rc']}: {' '.join(r.get('error', []))}")
        lines.append("")

    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig, axes = plt.subplots(1, 2, figsize=(11, 4.5), sharey=True)
        for ax, degree in zip(axes, (1, 2)):
            for label in labels:
                for ranks in (1, 2):
                    pts = sorted((r["dofs"], r["seconds_per_step"]) for r in ok
                                 if r["label"] == label and r["degree"] == degree
                                 and r["ranks"] == ranks)
                    if pts:
                        ax.loglog(*zip(*pts), "o-" if ranks == 1 else "s--",
                                  label=label + (" np2" if ranks == 2 else ""))
            ax.set_title(f"Q{degree} cantilever")
            ax.set_xlabel("dofs")
            ax.grid(True, which="both", alpha=0.3)
        axes[0].set_ylabel("seconds per step")
        axes[1].legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(os.path.join(doc, "performance.png"), dpi=110)
        lines += ["![seconds per step against dofs](performance.png)", ""]
    except ImportError:
        pass
    with open(os.path.join(doc, "performance.md"), "w") as f:
        f.write("\n".join(lines))


if __name__ == "__main__":
    main()
