#!/usr/bin/python3
"""vbe against FEniCSx on the bench cantilever, side by side in one run.

    /usr/bin/python3 bench/performance/run.py            (after scripts/build)
    /usr/bin/python3 bench/performance/run.py --sizes 4,8 --no-q2   (quick)

For each size (Q1 with 5k x k x k cells, and Q2 on k/2 with about the same
dofs) it runs, interleaved: vbe with its defaults and with each solver, and
FEniCSx 0.5 (python3-dolfinx, installed here with apt if missing) with
CG+GAMG and MUMPS; 3 backward Euler steps each. Writes doc/performance.md
and doc/performance.png (seconds per step against dofs), with the time
breakdown per Newton iteration, the peak memory and the tip displacement of
both codes.
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from vbe_bench import ROOT, VBE, keep_faster, machine_note, read_timings, vt  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
SCENE = os.path.join(HERE, "cantilever.prm")
PEER = os.path.join(HERE, "fenicsx_cantilever.py")
STEPS = 3
# vbe variants: label -> overrides (the default is what a new user gets).
# (At these sizes 'auto' is cg + amg, so that variant is the default row.)
VBE_VARIANTS = [
    ("vbe default (auto)", []),
    ("vbe mumps", ["Linear solver/Solver=mumps"]),
    ("vbe klu", ["Linear solver/Solver=klu"]),
]
# The quality of the AMG hierarchy alone, from 10k dofs: every solve to the
# fixed 1e-8 with a hierarchy built for its own matrix, so that the CG
# iteration counts measure the preconditioner, not the inexact-Newton
# tolerance or the reuse rule.
AMG_QUALITY = ("vbe cg+amg, fixed 1e-8, fresh AMG",
               ["Linear solver/Solver=cg", "Linear solver/Forcing term=fixed",
                "Linear solver/AMG reuse=interval"])
PEER_VARIANTS = [("FEniCSx cg+gamg", "gamg"), ("FEniCSx mumps", "mumps")]


def ensure_fenicsx():
    try:
        subprocess.run(["/usr/bin/python3", "-c", "import dolfinx"], check=True,
                       capture_output=True)
    except subprocess.CalledProcessError:
        sudo = [] if os.geteuid() == 0 else ["sudo"]
        env = dict(os.environ, DEBIAN_FRONTEND="noninteractive")
        subprocess.run(sudo + ["apt-get", "install", "-y", "-qq",
                               "--no-install-recommends", "python3-dolfinx"],
                       check=True, env=env)


def timed(cmd):
    """Runs cmd under GNU time; returns (stdout, peak RSS in MB, return code)."""
    with tempfile.NamedTemporaryFile(mode="r") as rss:
        done = vt.run(["/usr/bin/time", "-f", "%M", "-o", rss.name] + cmd)
        try:
            peak = float(rss.read().strip().splitlines()[-1]) / 1024.0
        except (ValueError, IndexError):
            peak = float("nan")
    return done, peak


def run_vbe(k, degree, overrides, ranks, out_dir):
    cells = f"{5 * k}, {k}, {k} : 0, 0, 0 : 1, 0.2, 0.2 : true"
    cmd = vt.on_ranks(vt.vbe_command(VBE, "run", SCENE, [
        f"Mesh/Generator arguments={cells}",
        f"Discretization/Finite element degree={degree}",
        f"Output/Directory={out_dir}"] + list(overrides)), ranks)
    done, peak = timed(cmd)
    result = {"rc": done.returncode, "peak_rss_mb": peak}
    if done.returncode != 0:
        result["error"] = (done.stderr or done.stdout).strip().splitlines()[-1:] 
        return result
    rows = vt.read_rows(os.path.join(out_dir, "statistics.csv"))
    probes = vt.read_rows(os.path.join(out_dir, "probes.csv"))
    timings = read_timings(os.path.join(out_dir, "timings.txt"))
    steps = rows[1:]
    newton = sum(int(r["newton_iterations"]) for r in steps)
    wall = [float(r["wall_seconds"]) for r in rows]
    result.update({
        # Steps 2..n: the steady state (step 1 also builds vbe's first AMG
        # hierarchy or factorization); all steps reported too.
        "seconds_per_step": (wall[-1] - wall[1]) / (len(steps) - 1),
        "seconds_per_step_all": (wall[-1] - wall[0]) / len(steps),
        "newton": newton,
        "linear": sum(int(r["linear_iterations"]) for r in steps),
        "tip": [float(probes[-1][c]) for c in ("ux", "uy", "uz")],
        "per_iteration": {s: timings.get(s, (0, 0.0))[1] / max(newton, 1)
                          for s in ("assembly", "linear setup", "linear solve",
                                    "line search")},
        "output": timings.get("output", (0, 0.0))[1],
        "steps": len(steps),
    })
    return result


def run_peer(k, degree, solver, ranks):
    cmd = vt.on_ranks(["/usr/bin/python3", PEER, "--k", str(k), "--degree",
                       str(degree), "--solver", solver, "--steps", str(STEPS)],
                      ranks)
    done, peak = timed(cmd)
    lines = [l for l in done.stdout.splitlines() if l.startswith("{")]
    if done.returncode != 0 or not lines:
        return {"rc": done.returncode or 1, "peak_rss_mb": peak,
                "error": done.stderr.strip().splitlines()[-1:]}
    data = json.loads(lines[-1])
    # Steps 2..n, as for vbe (the forms are compiled before the
    # measurement, so step 1 holds only first-time setup).
    times = data["seconds_per_step"][1:] or data["seconds_per_step"]
    return {"rc": 0, "peak_rss_mb": peak, "dofs": data["dofs"],
            "seconds_per_step": sum(times) / len(times),
            "seconds_per_step_all": sum(data["seconds_per_step"]) /
            len(data["seconds_per_step"]),
            "newton": sum(data["newton_iterations"]), "tip": data["tip"]}


def dofs_of(k, degree):
    n = degree * k
    return 3 * (5 * n + 1) * (n + 1) ** 2


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--sizes", default="4,8,16,32",
                        help="Q1 k values (5k x k x k cells)")
    parser.add_argument("--no-q2", action="store_true")
    parser.add_argument("--no-peer", action="store_true")
    parser.add_argument("--output", default=os.path.join(ROOT, "doc"))
    parser.add_argument("--repeat", type=int, default=2,
                        help="interleaved rounds; the fastest of each is kept "
                             "(this machine's wall times vary by tens of %%)")
    args = parser.parse_args()
    if not args.no_peer:
        ensure_fenicsx()
        # Compile the FEniCSx forms once, outside the measurement.
        for degree in (1, 2):
            run_peer(2, degree, "gamg", 1)
    cases = [(k, 1) for k in map(int, args.sizes.split(","))]
    if not args.no_q2:
        cases += [(k // 2, 2) for k, _ in list(cases) if k >= 4]
    plan = []
    for k, degree in cases:
        n = dofs_of(k, degree)
        big = n > 200000
        for label, overrides in VBE_VARIANTS:
            # KLU's and MUMPS' fill grows too fast in 3D to finish there.
            if (big and "mumps" in label) or (n > 20000 and "klu" in label):
                continue
            for ranks in ([1, 2] if label.endswith("(auto)") and n > 5000 else [1]):
                plan.append(("vbe", label, overrides, k, degree, n, ranks))
            if label.endswith("(auto)") and n > 5000:
                # One core in all, for the MPI speed-up (np 1 uses both
                # cores through its threads).
                plan.append(("vbe", "vbe default, 1 thread",
                             ["Discretization/Assembly threads=1"], k, degree, n, 1))
        if n > 5000:
            plan.append(("vbe", AMG_QUALITY[0], AMG_QUALITY[1], k, degree, n, 1))
        if args.no_peer:
            continue
        for label, solver in PEER_VARIANTS:
            if big and solver == "mumps":
                continue
            for ranks in ([1, 2] if solver == "gamg" and n > 5000 else [1]):
                plan.append(("peer", label, solver, k, degree, n, ranks))
    best = {}
    with tempfile.TemporaryDirectory() as tmp:
        for round_ in range(args.repeat):
            for i, (code, label, what, k, degree, n, ranks) in enumerate(plan):
                # The slowest runs once: their noise is small against them.
                if round_ > 0 and i in best and best[i].get("seconds_per_step", 0) > 20:
                    continue
                if code == "vbe":
                    r = run_vbe(k, degree, what, ranks, os.path.join(tmp, str(i)))
                else:
                    r = run_peer(k, degree, what, ranks)
                r.update(label=label, k=k, degree=degree, dofs=n, ranks=ranks,
                         rounds=round_ + 1)
                print(json.dumps(r), flush=True)
                keep_faster(best, i, r)
    results = [best[i] for i in sorted(best)]
    with open(os.path.join(args.output, "results", "performance.json"), "w") as f:
        json.dump(results, f, indent=1)
    subprocess.run(["/usr/bin/python3", os.path.join(HERE, "report.py"),
                    os.path.join(args.output, "results", "performance.json"),
                    args.output, machine_note()], check=True)


if __name__ == "__main__":
    main()
