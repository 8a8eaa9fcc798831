"""Shared helpers of the scene checkers (standard library only).

Every checker runs `vbe` in its own work folder, reads the CSV output and
records each comparison through a Checker, which prints what was compared
and the numbers when a check fails and exits nonzero at the end.
"""

import csv
import math
import os
import re
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ElementTree

sys.dont_write_bytecode = True

# OpenMPI refuses to run as root (CI containers) unless told.
MPI_ENVIRONMENT = {
    "OMPI_ALLOW_RUN_AS_ROOT": "1",
    "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM": "1",
}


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


def fresh_directory(path):
    """An empty folder at path (a previous run's files would mask errors)."""
    if os.path.exists(path):
        shutil.rmtree(path)
    os.makedirs(path)
    return path


def run(command, cwd, timeout=300):
    """Runs command; returns the CompletedProcess (text mode)."""
    environment = dict(os.environ)
    environment.update(MPI_ENVIRONMENT)
    print("running: " + " ".join(command) + "   (in %s)" % cwd, flush=True)
    return subprocess.run(command, cwd=cwd, env=environment,
                          capture_output=True, text=True, timeout=timeout)


def require_success(checker, result, what):
    """Exit 0 or a fatal failure that shows the program's output."""
    if result.returncode != 0:
        checker.fatal("%s exited with %d (expected 0)\n--- stdout:\n%s\n"
                      "--- stderr:\n%s" % (what, result.returncode,
                                          result.stdout[-4000:],
                                          result.stderr[-4000:]))


def read_csv(path):
    """Rows of a CSV as dicts; numbers become float, other cells stay str."""
    rows = []
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            converted = {}
            for key, value in row.items():
                try:
                    converted[key] = float(value)
                except (TypeError, ValueError):
                    converted[key] = value
            rows.append(converted)
    return rows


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
