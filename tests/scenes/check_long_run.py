#!/usr/bin/python3
"""long_run_stability: a 10,000-step run keeps energy bounded and memory flat.

Scene (long_run.prm): a plane-strain Neo-Hookean cantilever, 16 x 2 Q2
cells, started undeformed with the bending velocity (0, A x^2), no
gravity; dt = 0.002 s, 10,000 steps (--steps N sets End time = N dt), one
VTU every 1000 steps, Quiet. Backward Euler's numerical dissipation is the
only damping. While vbe runs, the checker samples /proc/<pid>/status
(VmRSS, VmHWM, RssAnon) every 0.2 s together with the number of rows of
statistics.csv, i.e. memory against step. Checks

  * exit 0, nothing on stderr (serial runs), every row of statistics.csv
    present (steps 0..N, the last at t = N dt), every cell a finite
    number, converged = 1 and retries = 0 on every row, min_J within 1e-2
    of 1 (the small-strain regime the energy argument below assumes);
  * solution.pvd names the frames 0, 1000, ..., N and they exist;
  * the initial energy is the kinetic energy 1/2 rho A^2 h L^5 / 5 = 0.4 J
    (Q2 interpolates A x^2 exactly, 3-point Gauss integrates it exactly);
  * energy bounded: every total_energy E[n] <= E[0] + N tol, and every
    step E[n] <= E[n-1] + tol (see "Energy tolerance");
  * the scene really moves and is really damped: E[N] / E[0] is below
    exp(-1/2 (omega dt)^2 N), half the decay rate backward Euler gives
    the first bending mode (omega = 1.875^2 sqrt(E' h^2 / (12 rho L^4)),
    E' = E / (1 - nu^2) in plane strain: 4.76 rad/s; predicted E[N] / E[0]
    ~ exp(-(omega dt)^2 N) = 0.40 for N = 10,000, measured 0.402), and in
    the last tenth of the run the kinetic energy still exceeds 0.05 E[0]
    at some step and the tip probe still swings by more than 1 cm;
  * memory flat: between the first sample at or after step N/5 and the
    last sample taken while vbe was still stepping (step <= N - 1), VmRSS
    and VmHWM grow by less than 64 bytes per step, on every rank (see
    "Memory bound").

Energy tolerance. As in check_energy_decay.py: for convex W, the exact
minimizer of the incremental potential gives E[n] - E[n+1] >= 1/2
|v_{n+1} - v_n|_M^2 >= 0. Newton stops at |g| <= 1e-9 |g_0| (or at the
absolute 1e-10 N, which over a step of |dx| <= dt max|v| ~ 4e-4 m is
~1e-14 J); the residual adds r.(x_{n+1} - x_n) <= 1e-9 |g_0| |dx| to the
balance, and |g_0| |dx| is at most the energy moved in one step (<= E_0):
1e-9 E_0. The energies themselves carry an absolute round-off of about
6 mu eps V (psi is evaluated from F:F ~ dim and ln J at every quadrature
point), twice for a difference, so per step

    tol = 1e-9 E_0 + 2 * 6 mu eps V       (6.05e-10 J here).

Over N steps the gains can at most add up (if no step dissipated
anything), so E[n] <= E_0 + N tol for every n (6.05e-6 J = 1.5e-5 E_0 for
N = 10,000). In this scene every step dissipates ~ (omega dt)^2 E ~ 1e-4 E,
five orders above tol, so E[n] stays below E_0 (the printed max rise is
negative); an integrator or an energy term that gains energy fails both.

Memory bound. RSS is counted in 4 kB pages. The window is 0.8 N = 8000
steps; 64 bytes/step over it is 512 kB = 128 pages. What a non-leaking run
may still show there: the glibc heap grows in steps of at least 128 kB
(M_TOP_PAD) when fragmentation (not a leak) needs one more chunk, and a
few pages of code or data first touched late (the VTU writer runs every
1000 steps, first at step 0); two such heap steps are 264 kB, 34
bytes/step. Anything that keeps >= 64 bytes per step fails: a record of 8
doubles per step, a leaked deal.II Vector (object plus data), a string
per step; the per-step record vbe run used to keep for `vbe compare`
(StepStatistics ~ 180 bytes plus a probe vector, measured 430-500
bytes/step as RSS, because the doubling std::vector leaves its old block
in the heap) fails by a factor of 7, and 200 bytes/step by a factor of 3
(heaptrack of that binary after 1000 and 3000 steps: the heap grew only
at those RunResult sites, so without them the heap is flat). A
single leaked 32-byte chunk per step (256 kB over the window) is below
the resolution this window gives. VmHWM is bounded the same way: it also
catches memory that grows with the step count but is freed before the
next sample (e.g. a temporary copy of all previous rows).
"""

import math
import os
import sys
import time

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import scene_common as sc  # noqa: E402

# Must match long_run.prm.
A = 0.2               # v_y = A x^2, m/s
L, H = 1.0, 0.1       # plane strain: energies per metre of thickness
RHO = 1000.0
YOUNG, POISSON = 2e6, 0.3
MU = YOUNG / (2 * (1 + POISSON))
# First bending mode of the plane-strain cantilever (Euler-Bernoulli).
OMEGA = 1.875 ** 2 * math.sqrt(YOUNG / (1 - POISSON ** 2) * H ** 2 /
                               (12 * RHO * L ** 4))
TIME_STEP = 0.002
OUTPUT_INTERVAL = 1000
EPS = 2.0 ** -52

BYTES_PER_STEP_BOUND = 64.0
WINDOW_START = 0.2    # memory is compared from step WINDOW_START * N on
POLL_SECONDS = 0.2
TIMEOUT_SECONDS = 600


class RowCounter:
    """Counts the lines of a growing file without rereading it."""

    def __init__(self, path):
        self.path = path
        self.offset = 0
        self.lines = 0

    def rows(self):
        try:
            with open(self.path, "rb") as f:
                f.seek(0, os.SEEK_END)
                if f.tell() < self.offset:      # replaced: count anew
                    self.offset = self.lines = 0
                f.seek(self.offset)
                chunk = f.read()
        except OSError:
            return 0
        # Count whole lines only; a partly written row waits for its "\n".
        whole = chunk.rfind(b"\n") + 1
        self.lines += chunk.count(b"\n", 0, whole)
        self.offset += whole
        return max(0, self.lines - 1)   # minus the header


def memory(pid):
    """(VmRSS, VmHWM, RssAnon) of pid in kB, or None once it is gone."""
    try:
        with open("/proc/%d/status" % pid) as f:
            text = f.read()
    except OSError:
        return None
    values = {}
    for line in text.splitlines():
        key, _, value = line.partition(":")
        if key in ("VmRSS", "VmHWM", "RssAnon"):
            values[key] = int(value.split()[0])
    if "VmRSS" not in values:           # a zombie has no memory lines
        return None
    return values["VmRSS"], values["VmHWM"], values.get("RssAnon", 0)


def vbe_processes(root, vbe):
    """pids of the vbe processes among root and its descendants."""
    parents = {}
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            with open("/proc/%s/stat" % entry) as f:
                stat = f.read()
        except OSError:
            continue
        # pid (comm) state ppid ...; comm may hold spaces and parentheses.
        fields = stat[stat.rfind(")") + 2:].split()
        parents.setdefault(int(fields[1]), []).append(int(entry))
    found, todo = [], [root]
    while todo:
        pid = todo.pop()
        try:
            if os.path.realpath("/proc/%d/exe" % pid) == vbe:
                found.append(pid)
        except OSError:
            pass
        todo.extend(parents.get(pid, []))
    return sorted(found)


def growth(samples, pid, index, start, end):
    """Bytes per step of memory field index between two samples."""
    return (end[2][pid][index] - start[2][pid][index]) * 1024.0 / \
        (end[1] - start[1])


def slope(samples, pid, index):
    """Least-squares bytes per step of field index over the samples."""
    points = [(s[1], s[2][pid][index] * 1024.0) for s in samples
              if pid in s[2]]
    if len(points) < 2:
        return float("nan")
    mx = sum(p[0] for p in points) / len(points)
    my = sum(p[1] for p in points) / len(points)
    sxx = sum((p[0] - mx) ** 2 for p in points)
    sxy = sum((p[0] - mx) * (p[1] - my) for p in points)
    return sxy / sxx if sxx > 0 else float("nan")


def main():
    parser = sc.parser(__doc__)
    parser.add_argument("--scene", default=os.path.join(
        os.path.dirname(os.path.abspath(__file__)), "long_run.prm"))
    parser.add_argument("--steps", type=int, default=10000)
    parser.add_argument("--mpiexec", help="run on 2 ranks with this mpiexec")
    args = sc.parse(parser)
    vbe = os.path.realpath(args.vbe)  # as /proc/<pid>/exe names it
    n_steps = args.steps
    if n_steps < 100:
        parser.error("--steps must be at least 100")

    c, work = sc.begin("long_run_stability", args)
    out = os.path.join(work, "output")
    end_time = n_steps * TIME_STEP
    command = sc.on_ranks(sc.vbe_command(
        vbe, "run", args.scene, sc.output_sets(out, interval=None) +
        ["Time/End time=%r" % end_time]), 2 if args.mpiexec else 1, args.mpiexec)
    print("running: " + " ".join(command) + "   (in %s)" % work, flush=True)

    # --- run, sampling memory against step ---------------------------------
    counter = RowCounter(os.path.join(out, "statistics.csv"))
    samples = []        # (seconds, step, {pid: (VmRSS, VmHWM, RssAnon)})
    ranks = []
    start = time.time()
    with open(os.path.join(work, "stdout.txt"), "w") as stdout, \
            open(os.path.join(work, "stderr.txt"), "w") as stderr:
        process = sc.spawn(command, work, stdout=stdout, stderr=stderr)
        while process.poll() is None:
            if time.time() - start > TIMEOUT_SECONDS:
                process.kill()
                process.wait()
                c.fatal("vbe did not finish %d steps within %d s"
                        % (n_steps, TIMEOUT_SECONDS))
            if not ranks or len(ranks) < (2 if args.mpiexec else 1):
                ranks = [process.pid] if not args.mpiexec else \
                    vbe_processes(process.pid, vbe)
            # Memory first, then rows: the step a sample is charged to is
            # at least the one the process had reached when measured.
            values = {}
            for pid in ranks:
                m = memory(pid)
                if m is not None:
                    values[pid] = m
            rows = counter.rows()
            if rows > 0 and values:
                samples.append((time.time() - start, rows - 1, values))
            time.sleep(POLL_SECONDS)
    wall = time.time() - start
    with open(os.path.join(work, "stderr.txt")) as f:
        error_text = f.read()
    if process.returncode != 0:
        c.fatal("vbe run exited with %d (expected 0)\n--- stderr:\n%s"
                % (process.returncode, error_text[-4000:]))
    if not args.mpiexec:
        c.check(error_text == "", "vbe wrote to stderr: %r" % error_text[-2000:])

    # --- statistics.csv: every row, finite, converged ----------------------
    stats = sc.statistics(out)
    steps = [r["step"] for r in stats]
    if steps != [float(n) for n in range(n_steps + 1)]:
        c.fatal("statistics.csv has %d rows (steps %s ... %s), expected "
                "steps 0..%d" % (len(stats), steps[:3], steps[-3:], n_steps))
    c.check(sc.close(stats[-1]["time"], end_time, 1e-12, 0),
            "the run ended at t = %r, expected %r" % (stats[-1]["time"],
                                                      end_time))
    bad = ["step %d: %s = %r" % (r["step"], k, v) for r in stats
           for k, v in r.items() if not sc.is_number(v)]
    c.check(not bad, "%d cells of statistics.csv are not finite numbers: %s"
            % (len(bad), "; ".join(bad[:10])))
    for name, wanted in (("converged", 1), ("retries", 0)):
        off = [int(r["step"]) for r in stats
               if sc.is_number(r[name]) and r[name] != wanted]
        c.check(not off, "%s != %d at %d steps, the first %s"
                % (name, wanted, len(off), off[:10]))
    worst_J = min(stats, key=lambda r: r["min_J"] if sc.is_number(r["min_J"])
                  else -1)
    c.check(abs(worst_J["min_J"] - 1) < 1e-2,
            "step %d: min_J = %.6g; the scene is meant to stay at small "
            "strain (|J - 1| < 1e-2)" % (worst_J["step"], worst_J["min_J"]))
    frames = list(range(0, n_steps + 1, OUTPUT_INTERVAL))
    if frames[-1] != n_steps:
        frames.append(n_steps)
    sc.check_pvd(c, out, frames, rank_pieces=2 if args.mpiexec else 0)

    # --- energy bounded -----------------------------------------------------
    E = [r["total_energy"] for r in stats]
    E0 = E[0]
    exact = 0.5 * RHO * A ** 2 * H * L ** 5 / 5
    c.check(sc.close(stats[0]["kinetic_energy"], exact, 1e-9, 0) and
            stats[0]["elastic_energy"] == 0 and
            sc.close(E0, exact, 1e-9, 0),
            "step 0: kinetic %.12g, elastic %.12g, total %.12g; expected "
            "1/2 rho int |v0|^2 = %.12g, 0 and the same"
            % (stats[0]["kinetic_energy"], stats[0]["elastic_energy"], E0,
               exact))
    tol = 1e-9 * E0 + 2 * 6 * MU * EPS * (L * H)
    bound = E0 + n_steps * tol
    rise = max(E[1:]) - E0
    highest = max(range(1, len(E)), key=lambda n: E[n])
    c.check(E[highest] <= bound,
            "step %d: total energy %.12g exceeds E_0 + N tol = %.12g + %d * "
            "%.3g (rise %.3g)" % (highest, E[highest], E0, n_steps, tol,
                                  rise))
    gains = [(E[n] - E[n - 1], n) for n in range(1, len(E))]
    worst_gain, worst_step = max(gains)
    rising = [n for g, n in gains if g > tol]
    c.check(not rising,
            "total energy rose by more than tol = %.3g in %d steps; the "
            "worst, step %d: %.12g -> %.12g (+%.3g)"
            % (tol, len(rising), worst_step, E[worst_step - 1],
               E[worst_step], worst_gain))
    damping = (OMEGA * TIME_STEP) ** 2
    c.check(E[-1] < math.exp(-0.5 * damping * n_steps) * E0,
            "too little damping: E_N / E_0 = %.6f, expected below %.6f (half "
            "the first mode's backward Euler decay rate; the full rate gives "
            "%.6f)" % (E[-1] / E0, math.exp(-0.5 * damping * n_steps),
                       math.exp(-damping * n_steps)))
    tail = stats[n_steps - n_steps // 10:]
    late_kinetic = max(r["kinetic_energy"] for r in tail)
    c.check(late_kinetic > 0.05 * E0,
            "no motion left: the kinetic energy of the last %d steps stays "
            "below %.3g = %.4f E_0" % (len(tail), late_kinetic,
                                       late_kinetic / E0))
    probes = sc.probes(out)
    tip = [p["uy"] for p in probes if p["step"] >= tail[0]["step"]]
    swing = max(tip) - min(tip) if tip else 0.0
    c.check(swing > 0.01,
            "the tip swings by %.4g m in the last %d steps, expected > 1 cm"
            % (swing, len(tail)))

    # --- memory flat --------------------------------------------------------
    first = int(math.ceil(WINDOW_START * n_steps))
    window = [s for s in samples if first <= s[1] <= n_steps - 1]
    pids = sorted(set(p for s in window for p in s[2]))
    if not c.check(len(window) >= 2 and
                   window[-1][1] - window[0][1] >= 0.5 * n_steps and
                   len(pids) == (2 if args.mpiexec else 1),
                   "too few memory samples: %d samples (%d in steps %d..%d), "
                   "ranks %s" % (len(samples), len(window), first,
                                 n_steps - 1, pids)):
        c.finish()
    s0, s1 = window[0], window[-1]
    measured = []
    for pid in pids:
        rss = growth(window, pid, 0, s0, s1)
        hwm = growth(window, pid, 1, s0, s1)
        anon = growth(window, pid, 2, s0, s1)
        fit = slope(window, pid, 0)
        measured.append(rss)
        print("memory of pid %d: VmRSS %d -> %d kB, VmHWM %d -> %d kB, "
              "RssAnon %d -> %d kB between steps %d and %d (%d samples): "
              "%.1f, %.1f, %.1f bytes/step (least-squares VmRSS %.1f)"
              % (pid, s0[2][pid][0], s1[2][pid][0], s0[2][pid][1],
                 s1[2][pid][1], s0[2][pid][2], s1[2][pid][2], s0[1], s1[1],
                 len(window), rss, hwm, anon, fit), flush=True)
        c.check(rss < BYTES_PER_STEP_BOUND,
                "pid %d: VmRSS grows by %.1f bytes/step between steps %d and "
                "%d (bound %g)" % (pid, rss, s0[1], s1[1],
                                   BYTES_PER_STEP_BOUND))
        c.check(hwm < BYTES_PER_STEP_BOUND,
                "pid %d: VmHWM grows by %.1f bytes/step between steps %d and "
                "%d (bound %g)" % (pid, hwm, s0[1], s1[1],
                                   BYTES_PER_STEP_BOUND))

    print("long_run_stability: %d steps in %.1f s wall; VmRSS growth %s "
          "bytes/step (bound %g); max energy rise E[n] - E_0 = %.3g J "
          "(bound N tol = %.3g J), worst step gain %.3g J (tol %.3g J), "
          "E_N / E_0 = %.6f (first mode: %.6f), last-tenth max KE / E_0 = "
          "%.3f, tip swing %.4f m, min J %.6f"
          % (n_steps, wall, ", ".join("%.1f" % m for m in measured),
             BYTES_PER_STEP_BOUND, rise, n_steps * tol, worst_gain, tol,
             E[-1] / E0, math.exp(-damping * n_steps), late_kinetic / E0,
             swing, worst_J["min_J"]),
          flush=True)
    c.finish()


if __name__ == "__main__":
    main()
