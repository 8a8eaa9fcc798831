#!/usr/bin/python3
"""graceful_stop[_np2]: SIGTERM or SIGINT stops a run cleanly.

Runs the default scene (0.4 s, 40 steps), waits until statistics.csv has
a few rows, sends the signal (to vbe, or to mpirun with --mpiexec, which
forwards it to every rank, a SIGINT as SIGTERM) and expects within 60 s:

  * exit 1 and one stderr line "vbe: error: ...: stopped by SIGTERM (or
    SIGINT) after step N at t = ...";
  * statistics.csv with the rows of steps 0..N, every row whole (all
    columns), and probes.csv up to step N;
  * solution.pvd naming solution-N as its last frame, which exists
    (.vtu, or .pvtu with its pieces), and no temporary file left;
  * checkpoints/checkpoint-N, named in the line with the command that
    continues the run; that command finishes the run (exit 0), with the
    rows of steps 0..40 and every frame in solution.pvd.
"""

import os
import re
import signal
import subprocess
import sys
import time

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import scene_common as sc  # noqa: E402


def check_resume(c, name, command, out, n, line, work, mpiexec):
    """The stop left checkpoint-n and a command that continues the run."""
    c.check(os.path.isfile(os.path.join(out, "checkpoints",
                                        "checkpoint-%06d" % n, "state.txt")),
            "%s: no checkpoint of step %d" % (name, n))
    c.check(("--resume " + out) in line and "continue with:" in line,
            "%s: the line does not say how to continue: %r" % (name, line))
    result = sc.run(command + ["--resume", out], work, timeout=300)
    if not c.check(result.returncode == 0, "%s: the resume exited %d: %s"
                   % (name, result.returncode, result.stderr[-2000:])):
        return
    stats = sc.statistics(out)
    c.check([int(r["step"]) for r in stats] == list(range(41)),
            "%s: after the resume, statistics.csv has steps %r..%r"
            % (name, stats[0]["step"], stats[-1]["step"]))
    frames = sorted(set(list(range(0, 41, 5)) + [n]))
    sc.check_pvd(c, out, frames, rank_pieces=2 if mpiexec else 0)


def main():
    parser = sc.parser(__doc__, scene=True)
    parser.add_argument("--mpiexec")
    args = sc.parse(parser)
    c, work = sc.begin("graceful_stop", args)
    for number, name in ((signal.SIGTERM, "SIGTERM"), (signal.SIGINT, "SIGINT")):
        out = os.path.join(work, name)
        command = sc.on_ranks(sc.vbe_command(
            args.vbe, "run", args.scene,
            sc.output_sets(out, interval=None) + ["Time/End time=0.4"]),
            2 if args.mpiexec else 1, args.mpiexec)
        process = sc.spawn(command, work, stdout=subprocess.PIPE,
                           stderr=subprocess.PIPE, text=True)
        statistics = os.path.join(out, "statistics.csv")
        start = time.time()
        while sc.count_rows(statistics) < 4 and process.poll() is None and \
                time.time() - start < 120:
            time.sleep(0.2)
        process.send_signal(number)
        try:
            _, stderr = process.communicate(timeout=60)
        except subprocess.TimeoutExpired:
            process.kill()
            c.fatal("%s: vbe did not stop within 60 s" % name)
        lines = stderr.splitlines()
        if args.mpiexec:
            lines = [l for l in lines if l.startswith("vbe:")]
        c.check(process.returncode == 1, "%s: exit %d, expected 1"
                % (name, process.returncode))
        # mpirun hands a SIGINT on to the ranks as SIGTERM.
        wanted = "(SIGTERM|SIGINT)" if args.mpiexec else name
        match = re.search(r"stopped by %s after step (\d+) at t = " % wanted,
                          lines[0] if lines else "")
        if not c.check(len(lines) == 1 and match is not None,
                       "%s: stderr %r" % (name, stderr)):
            continue
        n = int(match.group(match.lastindex))
        stats = sc.read_csv(statistics)
        c.check([int(r["step"]) for r in stats] == list(range(n + 1)),
                "%s: statistics.csv steps %r, expected 0..%d"
                % (name, [r["step"] for r in stats][-3:], n))
        c.check(all(None not in r.values() and "" not in r.values() for r in stats),
                "%s: a statistics.csv row is not whole" % name)
        probes = sc.probes(out)
        c.check(probes and int(probes[-1]["step"]) == n,
                "%s: probes.csv ends at step %r, expected %d"
                % (name, probes[-1]["step"] if probes else None, n))
        frames = sorted(int(f[9:14]) for f in os.listdir(out)
                        if re.match(r"solution-\d{5}\.p?vtu$", f))
        sc.check_pvd(c, out, frames, rank_pieces=2 if args.mpiexec else 0)
        c.check(frames and frames[-1] == n,
                "%s: the last frame is %r, expected step %d" % (name, frames[-1:], n))
        stray = [f for f in os.listdir(out) if f.endswith(".tmp")]
        c.check(not stray, "%s: temporary files left: %r" % (name, stray))
        check_resume(c, name, command, out, n, lines[0], work, args.mpiexec)
    c.finish()


if __name__ == "__main__":
    main()
