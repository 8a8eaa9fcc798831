"""Shared pieces of bench/accuracy: running vbe on a scene or a sweep,
least-squares orders, number formats, the look of the plots. Running vbe
and reading its files: scripts/vbe_tools.py."""
import math
import os
import sys
import time

sys.dont_write_bytecode = True
HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))
import vbe_bench as vb  # noqa: E402
from vbe_bench import vt  # noqa: E402
from vbe_tools import lame, probe_rows, read_rows  # noqa: E402,F401  (used from here)
# scripts/ is on sys.path through vbe_bench. scripts/plot_sweep.py, the
# report of vbe sweep: its orders, error split and Pareto front, so that the
# doc shows what vbe sweep shows.
import plot_sweep  # noqa: E402,F401
from plot_sweep import fit  # noqa: E402,F401

ROOT = vb.ROOT
DOC = os.path.join(ROOT, "doc")

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:  # the doc is still written, without the plots
    plt = None


def pm(slope, se):
    if slope is None:
        return "-"
    return "%.3f" % slope if se is None else "%.3f ± %.3f" % (slope, se)


def g(x, digits=3):
    if x is None:
        return "-"
    return "%.*g" % (digits, x)


def norm(v):
    return math.sqrt(sum(a * a for a in v))


def sub(a, b):
    return [x - y for x, y in zip(a, b)]


def run_vbe(verb, scene, sets, out_dir, cwd, quiet=True):
    """Runs vbe (one rank) into out_dir without VTU frames; the
    CompletedProcess (.stdout, .seconds). A failed run stops the bench."""
    cmd = vt.vbe_command(vb.VBE, verb, scene,
                         list(sets) + vt.output_sets(out_dir, quiet))
    done = vt.run(cmd, cwd)
    if done.returncode != 0:
        sys.exit("vbe failed (exit %d): %s\n%s%s" % (
            done.returncode, " ".join(cmd), done.stdout[-2000:], done.stderr))
    return done


def run_scene(text, work, label, quiet=True):
    """Writes the scene text to work/label.prm and runs it into work/label;
    (the CompletedProcess, the folder)."""
    scene = vt.write_text(os.path.join(work, label + ".prm"), text)
    out = os.path.join(work, label)
    return run_vbe("run", scene, [], out, work, quiet), out


def sweep(scene, sets, work, name):
    """`vbe sweep scene --set ...`; returns (command, folder, rows)."""
    out = os.path.join(work, name)
    directory = os.path.join(out, "sweep")
    started = time.time()
    run_vbe("sweep", scene, list(sets) + ["Sweep/Directory=" + directory],
            out, work)
    rows = read_rows(os.path.join(directory, "sweep.csv"))
    print("  %s: %d runs and the reference in %.0f s" % (
        name, len(rows) - 1, time.time() - started), flush=True)
    # The documented command: repository-relative, no output folders.
    return (vt.shown_command("sweep", os.path.relpath(scene, ROOT), sets),
            directory, rows)


def label_axes(ax, xlabel, ylabel=None, title=None, fontsize=7, **legend):
    """The look of the accuracy plots: axis labels, a small title, a fine
    log-log grid and the legend."""
    ax.set_xlabel(xlabel)
    if ylabel:
        ax.set_ylabel(ylabel)
    if title:
        ax.set_title(title, fontsize=9)
    ax.grid(True, which="both", lw=0.3)
    ax.legend(fontsize=fontsize, **legend)


def save(fig, name):
    """Writes the figure to doc/name and closes it."""
    fig.tight_layout()
    fig.savefig(os.path.join(DOC, name), dpi=110)
    plt.close(fig)


def probe(row, k, dim=3):
    return [float(row["probe%d_u%s" % (k, "xyz"[d])]) for d in range(dim)]
