"""Shared helpers of vbe's tests and benchmarks: run the `vbe` executable
(a scene with --set overrides, on one rank or under mpirun), prepare its
work folders and read what it writes (statistics.csv, probes.csv, the
iteration log, comparison.csv, sweep.csv, timings.txt).

Standard library only: Debian's /usr/bin/python3 runs the tests, any
python3 the benches. A file of the checkout finds this one from its own
path, e.g. tests/scenes/scene_common.py:

    ROOT = os.path.dirname(os.path.dirname(os.path.dirname(
        os.path.abspath(__file__))))
    sys.path.insert(0, os.path.join(ROOT, "scripts"))
    import vbe_tools as vt
"""
import csv
import os
import shutil
import subprocess
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# OpenMPI refuses to run as root (CI containers, this VM) unless told.
MPI_ENVIRONMENT = {
    "OMPI_ALLOW_RUN_AS_ROOT": "1",
    "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM": "1",
}
# The terms of total_energy in statistics.csv (barrier_energy with contact).
ENERGY_TERMS = ("elastic_energy", "kinetic_energy", "gravitational_energy")


# ---------------------------------------------------------------- files

def fresh_directory(path):
    """An empty folder at path (a previous run's files would mask errors)."""
    if os.path.exists(path):
        shutil.rmtree(path)
    os.makedirs(path)
    return path


def write_text(path, text, encoding=None):
    """Writes text (a scene, a mesh) to path; returns path."""
    with open(path, "w", encoding=encoding) as f:
        f.write(text)
    return path


# ---------------------------------------------------------------- commands

def vbe_command(vbe, verb, scene, sets=(), args=()):
    """`vbe verb scene` with one --set per override, then args (--resume
    DIR, --variant ...)."""
    command = [vbe, verb, scene]
    for s in sets:
        command += ["--set", s]
    return command + list(args)


def output_sets(out, quiet=True, interval=0):
    """The overrides that send a run's files to folder out, without the
    progress lines (quiet) and without VTU frames (interval 0); None keeps
    the scene's own entry."""
    sets = ["Output/Directory=" + out]
    if quiet is not None:
        sets.append("Output/Quiet=" + ("true" if quiet else "false"))
    if interval is not None:
        sets.append("Output/Interval=%d" % interval)
    return sets


def mpi_prefix(ranks, mpiexec="mpirun", oversubscribe=True):
    """`mpiexec -np ranks`; --oversubscribe lets more ranks than cores run
    (3 ranks on this 2-core machine)."""
    return [mpiexec, "-np", str(ranks)] + (["--oversubscribe"] if oversubscribe
                                           else [])


def on_ranks(command, ranks, mpiexec="mpirun", oversubscribe=True):
    """command under mpiexec on ranks ranks; on one rank as it is."""
    if ranks <= 1:
        return list(command)
    return mpi_prefix(ranks, mpiexec, oversubscribe) + list(command)


def quote(arg):
    """arg as one shell word of a documented command."""
    return arg if all(c.isalnum() or c in "/._=,:-" for c in arg) else '"%s"' % arg


def shown_command(verb, scene, sets):
    """The documented `build/vbe verb scene --set ...` (scene as it should
    read in a doc: repository-relative, no output folder among sets)."""
    return " ".join(["build/vbe", verb, scene] +
                    [x for s in sets for x in ("--set", quote(s))])


# ---------------------------------------------------------------- running

def environment():
    """os.environ with MPI_ENVIRONMENT: what every process started here
    gets (a vbe under mpirun, and a vbe that mpirun starts itself)."""
    env = dict(os.environ)
    env.update(MPI_ENVIRONMENT)
    return env


def run(command, cwd=None, timeout=None, echo=False, check=False, errors=None):
    """Runs command with environment(), stdout and stderr captured as text;
    the CompletedProcess, with .seconds its wall time. A timeout raises
    subprocess.TimeoutExpired, check=True a nonzero exit
    CalledProcessError; errors="replace" for output that may not be text."""
    if echo:
        print("running: " + " ".join(command) + "   (in %s)" % cwd, flush=True)
    start = time.time()
    done = subprocess.run(command, cwd=cwd, env=environment(),
                          capture_output=True, text=True, errors=errors,
                          timeout=timeout, check=check)
    done.seconds = time.time() - start
    return done


def spawn(command, cwd=None, **options):
    """command started with environment() (subprocess.Popen with options:
    stdout, stderr, start_new_session, ...), for a run watched while it
    goes (signals, kills, memory)."""
    return subprocess.Popen(command, cwd=cwd, env=environment(), **options)


def before_banner(lines):
    """The stderr lines before the banner, framed by dashes, that mpirun
    adds after a nonzero exit: what vbe wrote."""
    for i, line in enumerate(lines):
        if line.startswith("-----"):
            return lines[:i]
    return lines


def vbe_errors(text):
    """The lines of vbe's output that report an error ("vbe: error: ...")."""
    return [l for l in text.splitlines() if l.startswith("vbe: error")]


def has_module(name, python="/usr/bin/python3"):
    """Whether python imports module name (vbe's plots need matplotlib)."""
    return subprocess.run([python, "-c", "import " + name],
                          capture_output=True).returncode == 0


# ---------------------------------------------------------------- reading

def read_rows(path, missing_ok=False):
    """The rows of a CSV as dicts of the cells as written (str); [] for a
    file that does not exist if missing_ok."""
    if missing_ok and not os.path.isfile(path):
        return []
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def number(cell):
    """float(cell), or the cell as it is (a label, a failure reason, "")."""
    try:
        return float(cell)
    except (TypeError, ValueError):
        return cell


def read_csv(path, missing_ok=False):
    """Rows of a CSV as dicts; numbers become float, other cells stay str."""
    return [{k: number(v) for k, v in row.items()}
            for row in read_rows(path, missing_ok)]


def statistics(out, missing_ok=False):
    """statistics.csv of the run in folder out, numbers as float: row 0 is
    the initial state, row n step n."""
    return read_csv(os.path.join(out, "statistics.csv"), missing_ok)


def probes(out, missing_ok=False):
    """probes.csv of the run in folder out, numbers as float: one row per
    step and probe point."""
    return read_csv(os.path.join(out, "probes.csv"), missing_ok)


def count_rows(path):
    """The data rows written so far to a CSV (0 while it does not exist)."""
    if not os.path.isfile(path):
        return 0
    with open(path) as f:
        return max(0, sum(1 for _ in f) - 1)


def probe_rows(rows, probe=0):
    """The rows of probes.csv of one probe point (its index in Output/Probe
    points), in step order."""
    return [r for r in rows if int(float(r["probe"])) == probe]


def by_attempt(log):
    """{(step, attempt): rows in iteration order} of an iteration log."""
    groups = {}
    for row in log:
        groups.setdefault((int(float(row["step"])), int(float(row["attempt"]))),
                          []).append(row)
    return groups


def last_attempts(log):
    """{step: rows of its last attempt} of an iteration log: the attempt
    that statistics.csv reports (the earlier ones failed and were retried
    with a smaller dt)."""
    last = {}
    for (step, _), rows in sorted(by_attempt(log).items()):
        last[step] = rows
    return last


def total(rows, key):
    """The sum of an integer column (iterations, retries, cuts) over rows."""
    return sum(int(float(r[key])) for r in rows)


def totals(rows):
    """Steps, Newton and linear iterations, retries and the wall time of a
    run's statistics rows (row 0, the initial state, is no step)."""
    steps = rows[1:]
    return {
        "steps": len(steps),
        "newton": total(steps, "newton_iterations"),
        "linear": total(steps, "linear_iterations"),
        "retries": total(steps, "retries"),
        "wall": float(rows[-1]["wall_seconds"]),
    }


def energy_scale(rows, terms=ENERGY_TERMS):
    """The largest magnitude of the energy terms over rows (at least
    1e-300): what an energy difference is measured against, since the terms
    of total_energy partly cancel."""
    return max([abs(r.get(k, 0.0)) for r in rows for k in terms] + [1e-300])


def energy_rises(rows, tolerance):
    """(step, rise) for every row whose total_energy exceeds the previous
    row's by more than tolerance."""
    E = [r["total_energy"] for r in rows]
    return [(int(rows[n]["step"]), E[n] - E[n - 1])
            for n in range(1, len(E)) if E[n] > E[n - 1] + tolerance]


def read_timings(path):
    """Section -> (calls, seconds) from a TimerOutput summary (timings.txt);
    'total' is the wall clock of the whole run."""
    sections = {}
    with open(path) as f:
        for line in f:
            parts = [p.strip() for p in line.strip().strip("|").split("|")]
            if len(parts) == 4 and parts[1].isdigit():
                seconds = parts[2].rstrip("s")
                sections[parts[0]] = (int(parts[1]), float(seconds))
            elif line.startswith("| Total wallclock"):
                sections["total"] = (1, float(parts[1].rstrip("s")))
    return sections


# ---------------------------------------------------------------- physics

def lame(E, nu):
    """The Lame constants (lambda, mu) of Young's modulus E and Poisson's
    ratio nu."""
    return E * nu / ((1 + nu) * (1 - 2 * nu)), E / (2 * (1 + nu))
