#!/usr/bin/python3
"""resume_after_kill[_amg|_np2]: a run killed with SIGKILL and resumed from
its checkpoints gives the uninterrupted run's answer.

1. Runs the scene uninterrupted, with a checkpoint every 4 steps.
2. Runs it again into another folder and kills every process of it with
   SIGKILL at --kills seeded random steps (a node that dies: no handler
   runs), resuming each time with `vbe run FILE --resume DIR`, then lets the
   last resume finish.
3. Expects statistics.csv (every column but wall_seconds) and probes.csv
   equal to the uninterrupted run's to 1e-12 relative, the final frame
   byte for byte but deal.II's date stamp (same bits: the same vectors),
   solution.pvd naming the same frames (all present), the newest two
   checkpoints kept, no partial checkpoint or temporary file left.

resume_after_kill_bdf2_adaptive, _midpoint, _newmark_np2: the same with
another integrator (--set Time/Integrator=...): its history (x_{n-1},
v_{n-1}, the acceleration, the dt controller's last error ratio) travels in
the checkpoint.

contact_bodies_resume_after_kill: the same with the two balls
(parameters/contact_two_balls.prm, MUMPS), killed in contact steps; it
also compares body_forces.csv and contact_forces.csv. Checkpoints drop the
widened contact pattern of the Hessian too (a resumed run starts from the cells' pattern,
and the pattern decides a direct solver's ordering, so round-off).

Checkpoints drop the lagged AMG hierarchy, so the solver path of a resumed
run is the uninterrupted one's also with CG + AMG (--solver cg).

With --errors it also checks that a resume that cannot be right is a
one-line error (exit 2) that changes nothing: another rank count, another
scene, a damaged checkpoint, no checkpoint; and that a finished run can be
continued to a later end time.
"""

import os
import random
import shutil
import signal
import subprocess
import sys
import time

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import scene_common as sc  # noqa: E402

INTERVAL = 4       # steps between checkpoints
END_TIME = "0.4"   # 40 steps of the default scene


def processes_writing(folder):
    """PIDs of the processes whose command line names output folder."""
    found = []
    for pid in os.listdir("/proc"):
        if not pid.isdigit() or int(pid) == os.getpid():
            continue
        try:
            with open("/proc/%s/cmdline" % pid, "rb") as f:
                words = f.read().split(b"\0")
        except OSError:
            continue
        if ("Output/Directory=" + folder).encode() in words:
            found.append(int(pid))
    return found


class Runner:
    def __init__(self, args, work):
        self.vbe = os.path.abspath(args.vbe)
        self.scene = os.path.abspath(args.scene)
        self.mpiexec = args.mpiexec
        self.ranks = args.ranks
        self.solver = args.solver
        self.end_time = args.end_time
        self.sets = args.set
        self.work = work

    def command(self, folder, extra=(), ranks=None):
        """extra: more arguments (--resume DIR, --set ...)."""
        sets = sc.output_sets(folder, interval=None) + [
            "Time/End time=" + self.end_time,
            "Output/Checkpoint interval=%d" % INTERVAL,
            "Linear solver/Solver=" + self.solver] + self.sets
        return sc.on_ranks(sc.vbe_command(self.vbe, "run", self.scene, sets, extra),
                           ranks or self.ranks, self.mpiexec)

    def run(self, folder, extra=(), ranks=None):
        return sc.run(self.command(folder, extra, ranks), self.work, timeout=300)

    def run_and_kill(self, folder, kill_step, extra=()):
        """Starts a run and SIGKILLs all of it once step kill_step is in
        statistics.csv; the step it had reached (None: it ended first)."""
        command = self.command(folder, extra)
        print("running, to kill after step %d: %s" % (kill_step, " ".join(command)),
              flush=True)
        process = sc.spawn(command, self.work, stdout=subprocess.DEVNULL,
                           stderr=subprocess.DEVNULL, start_new_session=True)
        statistics = os.path.join(folder, "statistics.csv")
        start = time.time()
        while process.poll() is None and time.time() - start < 300:
            if sc.count_rows(statistics) > kill_step:
                for pid in processes_writing(folder) + [process.pid]:
                    try:
                        os.kill(pid, signal.SIGKILL)
                    except ProcessLookupError:
                        pass
                process.wait()
                while processes_writing(folder):
                    time.sleep(0.05)
                return sc.count_rows(statistics) - 1
            time.sleep(0.02)
        process.wait()
        return None


def compare_csv(c, reference, resumed, name):
    a = sc.read_csv(os.path.join(reference, name))
    b = sc.read_csv(os.path.join(resumed, name))
    if not c.check(len(a) == len(b), "%s: %d rows resumed, %d uninterrupted"
                   % (name, len(b), len(a))):
        return
    worst = 0.0
    for i, (x, y) in enumerate(zip(a, b)):
        for key in x:
            if key == "wall_seconds":
                continue
            if isinstance(x[key], float) and isinstance(y[key], float):
                scale = max(abs(x[key]), abs(y[key]), 1e-300)
                worst = max(worst, abs(x[key] - y[key]) / scale)
            elif x[key] != y[key]:
                worst = float("inf")
    print("%s: largest relative difference %.3g over %d rows" % (name, worst, len(a)))
    c.check(worst <= 1e-12, "%s differs from the uninterrupted run: largest "
            "relative difference %.3g > 1e-12" % (name, worst))


def without_stamp(data):
    """The file without deal.II's "generated ... on <date> at <time>" line."""
    return b"\n".join(l for l in data.split(b"\n")
                      if b"generated by the deal.II library" not in l)


def final_frame_files(folder):
    names = sorted(f for f in os.listdir(folder) if f.startswith("solution-")
                   and f.endswith("vtu"))
    last = names[-1][:len("solution-00000")]
    return [f for f in names if f.startswith(last)]


def check_leftovers(c, folder):
    checkpoints = sorted(os.listdir(os.path.join(folder, "checkpoints")))
    c.check(len(checkpoints) == 2 and all(n.startswith("checkpoint-") and "." not in n
                                          for n in checkpoints),
            "%s/checkpoints holds %r, expected the newest two" % (folder, checkpoints))
    stray = [f for f in os.listdir(folder) if f.endswith(".tmp")]
    c.check(not stray, "temporary files left in %s: %r" % (folder, stray))


def check_kills(c, runner, reference, args):
    killed = os.path.join(runner.work, "killed")
    planned = sc.count_rows(os.path.join(reference, "statistics.csv")) - 1
    generator = random.Random(args.seed)
    kill_steps = sorted(generator.sample(range(INTERVAL + 1, planned - 1), args.kills))
    if args.kill_steps:
        kill_steps = [int(k) for k in args.kill_steps.split(",")]
    print("kills after steps %s of %d" % (kill_steps, planned), flush=True)
    reached = runner.run_and_kill(killed, kill_steps[0])
    survived = 0
    for k in kill_steps[1:] + [None]:
        if reached is None:
            c.fatal("the run ended before it could be killed")
        if k is None:
            result = runner.run(killed, ["--resume", killed])
            sc.require_success(c, result, "the last resume")
        else:
            reached = runner.run_and_kill(killed, max(k, reached + 1),
                                          ["--resume", killed])
        survived += 1
    print("kills survived: %d" % survived, flush=True)
    compare_csv(c, reference, killed, "statistics.csv")
    compare_csv(c, reference, killed, "probes.csv")
    for name in ("body_forces.csv", "contact_forces.csv"):
        if os.path.exists(os.path.join(reference, name)):
            compare_csv(c, reference, killed, name)
    frames = final_frame_files(reference)
    for name in frames:
        with open(os.path.join(reference, name), "rb") as f:
            a = f.read()
        path = os.path.join(killed, name)
        b = open(path, "rb").read() if os.path.isfile(path) else b""
        c.check(without_stamp(a) == without_stamp(b),
                "final frame %s differs from the uninterrupted run's" % name)
    steps = sorted({int(f[9:14]) for f in os.listdir(reference)
                    if f.startswith("solution-")})
    sc.check_pvd(c, killed, steps, rank_pieces=args.ranks if args.ranks > 1 else 0)
    with open(os.path.join(reference, "solution.pvd"), "rb") as f:
        a = without_stamp(f.read())
    with open(os.path.join(killed, "solution.pvd"), "rb") as f:
        b = without_stamp(f.read())
    c.check(a == b, "solution.pvd differs from the uninterrupted run's")
    check_leftovers(c, killed)


def expect_refusal(c, runner, folder, extra, what, ranks=None, wanted=""):
    """A one-line error, exit 2, and statistics.csv untouched."""
    statistics = os.path.join(folder, "statistics.csv")
    before = open(statistics, "rb").read() if os.path.isfile(statistics) else None
    result = runner.run(folder, extra, ranks)
    lines = [l for l in result.stderr.splitlines() if l.startswith("vbe:")]
    c.check(result.returncode == 2, "%s: exit %d, expected 2 (stderr %r)"
            % (what, result.returncode, result.stderr[-500:]))
    c.check(len(lines) == 1 and wanted in lines[0],
            "%s: expected one line naming '%s', got %r" % (what, wanted, lines))
    after = open(statistics, "rb").read() if os.path.isfile(statistics) else None
    c.check(before == after, "%s: statistics.csv changed" % what)


def check_errors(c, runner, reference):
    copy = os.path.join(runner.work, "copy")
    shutil.copytree(reference, copy)
    newest = sorted(os.listdir(os.path.join(copy, "checkpoints")))[-1]
    if runner.mpiexec:
        expect_refusal(c, runner, copy, ["--resume", copy], "another rank count",
                       ranks=2, wanted="resume with mpirun -np 1")
    expect_refusal(c, runner, copy, ["--resume", copy,
                                     "--set", "Time/Time step=0.02"],
                   "another scene", wanted="the scene differs")
    expect_refusal(c, runner, copy, ["--resume", os.path.join(runner.work, "none")],
                   "no such folder", wanted="no such folder")
    empty = sc.fresh_directory(os.path.join(runner.work, "empty"))
    expect_refusal(c, runner, empty, ["--resume", empty], "no checkpoint",
                   wanted="holds no checkpoint")
    rank_file = os.path.join(copy, "checkpoints", newest, "rank-0000.bin")
    data = bytearray(open(rank_file, "rb").read())
    data[len(data) // 2] ^= 0x40
    open(rank_file, "wb").write(bytes(data))
    expect_refusal(c, runner, copy, ["--resume", copy], "a damaged checkpoint",
                   wanted="damaged")
    # The older checkpoint is whole: resuming from it reproduces the end.
    older = os.path.join(copy, "checkpoints",
                         sorted(os.listdir(os.path.join(copy, "checkpoints")))[0])
    result = runner.run(copy, ["--resume", older])
    sc.require_success(c, result, "resume from the older checkpoint")
    compare_csv(c, reference, copy, "statistics.csv")
    # A finished run continues to a later end time.
    result = runner.run(copy, ["--resume", copy, "--set", "Time/End time=0.5"])
    sc.require_success(c, result, "continuing to t = 0.5")
    stats = sc.statistics(copy)
    c.check([int(r["step"]) for r in stats] == list(range(51)) and
            abs(stats[-1]["time"] - 0.5) < 1e-12,
            "continued run: steps %r..%r, end time %r"
            % (stats[0]["step"], stats[-1]["step"], stats[-1]["time"]))


def main():
    parser = sc.parser(__doc__, scene=True)
    parser.add_argument("--mpiexec")
    parser.add_argument("--ranks", type=int, default=1)
    parser.add_argument("--solver", default="klu")
    parser.add_argument("--kills", type=int, default=3)
    parser.add_argument("--seed", type=int, default=12)
    parser.add_argument("--errors", action="store_true")
    parser.add_argument("--end-time", default=END_TIME)
    parser.add_argument("--kill-steps", default="",
                        help="steps to kill after, e.g. 15,17,20 (default: "
                             "--kills seeded random ones)")
    parser.add_argument("--name", default="resume_after_kill")
    parser.add_argument("--set", action="append", default=[],
                        help="an entry of the scene for every run, e.g. "
                             "Time/Integrator=bdf2 (repeatable)")
    args = sc.parse(parser)
    c, work = sc.begin(args.name, args)
    runner = Runner(args, work)
    reference = os.path.join(work, "uninterrupted")
    sc.require_success(c, runner.run(reference), "the uninterrupted run")
    check_kills(c, runner, reference, args)
    if args.errors:
        check_errors(c, runner, reference)
    c.finish()


if __name__ == "__main__":
    main()
