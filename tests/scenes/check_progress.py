#!/usr/bin/python3
"""progress_line: the progress report of a run (Output/Progress interval).

The default scene, 0.12 s (12 steps), with a progress interval of 0.02 s,
so that reports come at once (a log gets one every 6 intervals, 0.12 s).
Asserted, stdout a pipe (a log):
- at least 2 plain lines "vbe: progress: t = T s of END s (P%), R steps/s,
  E s to the end"; END is the end time; T increases from line to line and
  the last is the end time (to 1e-9 s); P = 100 T / END to the 0.05 printed;
  R > 0; E a number >= 0, 0 on the last line; no '\\r' in a log;
- Output/Quiet = true and Progress interval = 0 print no progress line.
stdout a terminal (a pseudo-terminal): every report but the last starts
with '\\r' and the erase-line code and ends without a newline (it is
rewritten in place); the last one ends the line; the step table is still
printed, one line per step.
"""

import os
import pty
import re
import subprocess
import sys

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import scene_common as sc  # noqa: E402

END_TIME = 0.12
LINE = re.compile(r"vbe: progress: t = (\S+) s of (\S+) s \((\S+)%\), (\S+) "
                  r"steps/s, (\S+) s(?: \(\d+:\d\d:\d\d\))? to the end$")


def sets(out, *more):
    return ["Output/Directory=" + out, "Time/End time=%g" % END_TIME,
            "Output/Progress interval=0.02", "Output/Interval=0"] + list(more)


def progress_lines(text):
    return [l for l in text.split("\n") if "vbe: progress:" in l]


def check_log(c, args, work):
    out = os.path.join(work, "log")
    result = sc.run(sc.vbe_command(args.vbe, "run", args.scene, sets(out)), work)
    sc.require_success(c, result, "vbe run (log)")
    lines = progress_lines(result.stdout)
    c.check(len(lines) >= 2, "%d progress lines in a log, expected >= 2:\n%s"
            % (len(lines), result.stdout[-3000:]))
    c.check("\r" not in result.stdout, "a log has '\\r' in it")
    times = []
    for line in lines:
        m = LINE.match(line)
        if not c.check(m is not None, "malformed progress line %r" % line):
            continue
        t, end, percent, rate, eta = (float(x) for x in m.groups())
        times.append(t)
        c.check(abs(end - END_TIME) < 1e-12, "end time %r in %r" % (end, line))
        c.check(abs(percent - 100 * t / END_TIME) <= 0.05 + 1e-9,
                "%r: %g%% of %g s" % (line, percent, END_TIME))
        c.check(rate > 0, "%r: steps/s %g" % (line, rate))
        c.check(eta >= 0, "%r: time to the end %g < 0" % (line, eta))
    if times:
        c.check(all(b > a for a, b in zip(times, times[1:])),
                "simulated times do not increase: %s" % times)
        c.check(abs(times[-1] - END_TIME) < 1e-9,
                "the last report is at t = %g, not at the end %g"
                % (times[-1], END_TIME))
        m = LINE.match(lines[-1])
        c.check(m is not None and float(m.group(5)) == 0,
                "the last report's time to the end is not 0: %r" % lines[-1])
    print("log: %d progress lines, t = %s" % (len(lines), times))


def check_silent(c, args, work):
    for label, extra in (("quiet", "Output/Quiet=true"),
                         ("off", "Output/Progress interval=0")):
        out = os.path.join(work, label)
        result = sc.run(sc.vbe_command(args.vbe, "run", args.scene,
                                       sets(out) + [extra]), work)
        sc.require_success(c, result, "vbe run (%s)" % label)
        lines = progress_lines(result.stdout)
        c.check(not lines, "%s: progress lines %s" % (label, lines[:3]))


def run_on_terminal(command, cwd):
    """command's stdout through a pseudo-terminal: (exit code, bytes)."""
    leader, follower = pty.openpty()
    process = subprocess.Popen(command, cwd=cwd, stdout=follower,
                               stderr=subprocess.PIPE, env=sc.vt.environment())
    os.close(follower)
    chunks = []
    while True:
        try:
            chunk = os.read(leader, 65536)
        except OSError:  # the terminal closed: the run is over
            break
        if not chunk:
            break
        chunks.append(chunk)
    os.close(leader)
    process.wait(timeout=300)
    return process.returncode, b"".join(chunks).decode()


def check_terminal(c, args, work):
    out = os.path.join(work, "terminal")
    command = sc.vbe_command(args.vbe, "run", args.scene, sets(out))
    print("running on a pseudo-terminal: " + " ".join(command), flush=True)
    code, text = run_on_terminal(command, work)
    c.check(code == 0, "on a terminal: exit %d" % code)
    text = text.replace("\r\n", "\n")  # the terminal's own newlines
    erase = "\r\x1b[K"
    reports = text.split(erase)[1:]
    c.check(len(reports) >= 3, "%d reports on a terminal:\n%r"
            % (len(reports), text[-2000:]))
    last = [r for r in reports if r.startswith("vbe: progress:")]
    if last:
        tail = last[-1]
        c.check("\n" in tail and LINE.match(tail.split("\n")[0]) is not None,
                "the last report does not end its line: %r" % tail[:200])
    for r in last[:-1]:
        # A report is followed by the next erase (the next step's line
        # goes above it), not by a newline of its own.
        c.check(LINE.match(r) is not None and "\n" not in r,
                "a report on a terminal that is not rewritten: %r" % r[:200])
    steps = [l for l in text.replace(erase, "\n").split("\n")
             if re.match(r"^\s*\d+\s+\d\.\d{3}e", l)]
    c.check(len(steps) == round(END_TIME / 0.01),
            "on a terminal: %d step lines, expected %d"
            % (len(steps), round(END_TIME / 0.01)))


def main():
    parser = sc.parser(__doc__, scene=True)  # parameters/default.prm
    args = sc.parse(parser)
    c, work = sc.begin("progress_line", args)
    check_log(c, args, work)
    check_silent(c, args, work)
    check_terminal(c, args, work)
    c.finish()


if __name__ == "__main__":
    main()
