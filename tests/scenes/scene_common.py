"""Shared helpers of the scene checkers (standard library only).

Every checker runs `vbe` in its own work folder, reads the CSV output and
records each comparison through a Checker, which prints what was compared
and the numbers when a check fails and exits nonzero at the end. Running
vbe and reading its files: scripts/vbe_tools.py, re-exported here with the
checkers' defaults (every command echoed, 5 minutes at the most).
"""

import argparse
import math
import os
import re
import sys
import xml.etree.ElementTree as ElementTree

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(
    os.path.dirname(os.path.abspath(__file__)))), "scripts"))
import vbe_tools as vt  # noqa: E402
from vbe_tools import (  # noqa: E402,F401  (re-exported for the checkers)
    before_banner, by_attempt, count_rows, energy_rises, energy_scale,
    fresh_directory, has_module, last_attempts, mpi_prefix, on_ranks,
    output_sets, probe_rows, probes, read_csv, spawn, statistics, total,
    vbe_command, write_text)


class Checker:
    """Collects the outcome of every check; finish() sets the exit code."""

    def __init__(self, name):
        self.name = name
        self.n_checks = 0
        self.failures = []

    def check(self, condition, message):
        self.n_checks += 1
        if not condition:
            self.failures.append(message)
            print("FAIL: " + message, flush=True)
        return condition

    def fatal(self, message):
        """A failure after which nothing else can be checked."""
        self.failures.append(message)
        print("FAIL: " + message, flush=True)
        self.finish()

    def finish(self):
        if self.failures:
            print("%s: %d of %d checks FAILED" %
                  (self.name, len(self.failures), self.n_checks), flush=True)
            sys.exit(1)
        print("%s: all %d checks passed" % (self.name, self.n_checks),
              flush=True)
        sys.exit(0)


def parser(doc, scene=False):
    """The arguments ctest gives every checker: --vbe, --work-dir (and
    --scene); the description is the first line of doc."""
    p = argparse.ArgumentParser(description=doc.split("\n")[0])
    p.add_argument("--vbe", required=True)
    if scene:
        p.add_argument("--scene", required=True)
    p.add_argument("--work-dir", required=True)
    return p


def parse(p):
    """The parsed arguments, their paths absolute (the checkers run vbe in
    their work folders)."""
    args = p.parse_args()
    for name in ("vbe", "scene", "work_dir"):
        if getattr(args, name, None):
            setattr(args, name, os.path.abspath(getattr(args, name)))
    return args


def begin(name, args):
    """The Checker of a checker run and its emptied work folder."""
    return Checker(name), fresh_directory(args.work_dir)


def run(command, cwd, timeout=300, echo=True, errors=None):
    """Runs command (echoed) in cwd; the CompletedProcess (text mode)."""
    return vt.run(command, cwd, timeout, echo, errors=errors)


def require_success(checker, result, what):
    """Exit 0 or a fatal failure that shows the program's output."""
    if result.returncode != 0:
        checker.fatal("%s exited with %d (expected 0)\n--- stdout:\n%s\n"
                      "--- stderr:\n%s" % (what, result.returncode,
                                          result.stdout[-4000:],
                                          result.stderr[-4000:]))


def require_file(checker, path):
    """path, or a fatal failure if it is not a file (vbe did not write it)."""
    if not os.path.isfile(path):
        checker.fatal("%s does not exist" % path)
    return path


def run_scene(checker, vbe, scene, work, label, sets=(), ranks=1,
              mpiexec=None, timeout=300):
    """`vbe run scene --set ...` into work/label (on ranks ranks), a fatal
    failure unless it exits 0; (the output folder, the CompletedProcess)."""
    out = os.path.join(work, label)
    command = vt.on_ranks(vbe_command(vbe, "run", scene, [
        "Output/Directory=" + out] + list(sets)), ranks, mpiexec)
    result = run(command, work, timeout)
    require_success(checker, result, "vbe run " + label)
    return out, result


def close(a, b, relative, absolute):
    return abs(a - b) <= absolute + relative * max(abs(a), abs(b))


def is_number(x):
    return isinstance(x, float) and math.isfinite(x)


# ----------------------------------------------------------------------------
# Scene files: a tiny editor for the deal.II "subsection / set / end" format.

def _entry_pattern(entry):
    return re.compile(r"^(\s*)set\s+" + re.escape(entry) + r"\s*=.*$")


def set_entry(text, section, entry, value):
    """Sets `entry` of subsection path `section` ("A/B", "" for top level)
    to value; appends the entry to the subsection if the file lacks it."""
    wanted = [s for s in section.split("/") if s]
    lines = text.split("\n")
    stack = []
    insert_at = None
    for i, line in enumerate(lines):
        stripped = line.split("#", 1)[0].strip()
        match = re.match(r"^subsection\s+(.*\S)\s*$", stripped)
        if match:
            stack.append(match.group(1))
            continue
        if stripped == "end":
            if stack == wanted and insert_at is None:
                insert_at = i
            stack.pop()
            continue
        if stack == wanted:
            m = _entry_pattern(entry).match(line)
            if m:
                lines[i] = "%sset %s = %s" % (m.group(1), entry, value)
                return "\n".join(lines)
    if not wanted:
        return "set %s = %s\n" % (entry, value) + text
    if insert_at is None:
        raise KeyError("the scene text has no subsection " + section)
    lines.insert(insert_at, "  " * len(wanted) + "set %s = %s" % (entry, value))
    return "\n".join(lines)


# ----------------------------------------------------------------------------
# Output files.

def check_pvd(checker, directory, expected_steps, rank_pieces=0):
    """solution.pvd names one file per expected step, each exists; with
    rank_pieces > 0 each is a .pvtu whose rank_pieces pieces exist. Every
    solution-* file in the folder belongs to a record."""
    pvd = os.path.join(directory, "solution.pvd")
    if not checker.check(os.path.isfile(pvd), "%s does not exist" % pvd):
        return
    try:
        tree = ElementTree.parse(pvd)
    except ElementTree.ParseError as e:
        checker.check(False, "%s is not valid XML: %s" % (pvd, e))
        return
    datasets = tree.getroot().findall("./Collection/DataSet")
    named = [d.get("file") for d in datasets]
    suffix = ".pvtu" if rank_pieces else ".vtu"
    expected = ["solution-%05d%s" % (s, suffix) for s in expected_steps]
    checker.check(named == expected,
                  "solution.pvd names %s, expected %s" % (named, expected))
    referenced = set()
    for name in named:
        path = os.path.join(directory, name)
        referenced.add(name)
        if not checker.check(os.path.isfile(path) and
                             os.path.getsize(path) > 0,
                             "%s is named in solution.pvd but does not exist "
                             "(or is empty)" % path):
            continue
        if rank_pieces:
            try:
                pieces = [p.get("Source") for p in
                          ElementTree.parse(path).getroot().iter("Piece")]
            except ElementTree.ParseError as e:
                checker.check(False, "%s is not valid XML: %s" % (path, e))
                continue
            base = name[:-len(".pvtu")]
            wanted = ["%s.%04d.vtu" % (base, r) for r in range(rank_pieces)]
            checker.check(pieces == wanted,
                          "%s lists pieces %s, expected %s" %
                          (path, pieces, wanted))
            for p in pieces:
                piece = os.path.join(directory, p or "")
                referenced.add(p)
                checker.check(bool(p) and os.path.isfile(piece) and
                              os.path.getsize(piece) > 0,
                              "piece %s of %s does not exist" % (piece, path))
    stray = sorted(f for f in os.listdir(directory)
                   if f.startswith("solution-") and f not in referenced)
    checker.check(not stray,
                  "solution files in %s that no record names: %s" %
                  (directory, stray))
