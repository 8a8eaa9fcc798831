"""Shared helpers of the benchmark scripts: the vbe binary they measure, a
run of a scene that must not crash, and how they report the machine and
keep the faster of repeated runs. Running vbe and reading its files:
scripts/vbe_tools.py (`vt` here). Standard library only (Debian's
/usr/bin/python3)."""
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
import vbe_tools as vt  # noqa: E402
from vbe_tools import read_timings, totals  # noqa: E402,F401  (used from here)

VBE = os.environ.get("VBE", os.path.join(ROOT, "build", "vbe"))


def run(scene, overrides, out_dir, ranks=1):
    """Runs `vbe run scene --set ...` into out_dir (quiet, no frames);
    returns (statistics rows as written, timings, exit code). A failed
    simulation (exit 1) is a result; any other exit stops the bench."""
    cmd = vt.on_ranks(vt.vbe_command(VBE, "run", scene, list(overrides) +
                                     vt.output_sets(out_dir)), ranks)
    done = vt.run(cmd)
    if done.returncode not in (0, 1):
        sys.exit(f"benchmark run failed: {' '.join(cmd)}\n{done.stderr}")
    rows = vt.read_rows(os.path.join(out_dir, "statistics.csv"))
    return rows, read_timings(os.path.join(out_dir, "timings.txt")), done.returncode


def keep_faster(best, key, result):
    """Keeps in best[key] the faster of the runs with exit code 0 (by
    'seconds_per_step'); a failed run only while nothing has succeeded.
    The benches repeat runs interleaved because this machine's wall times
    vary by tens of percent."""
    old = best.get(key)
    if old is None or (result["rc"] == 0 and (
            old["rc"] != 0 or result["seconds_per_step"] < old["seconds_per_step"])):
        best[key] = result


def replace_marked(doc, begin, end, lines):
    """Replaces the text of doc from the line begin through the line end
    with lines (which hold both markers); a doc without them stops the
    bench, so that no table is lost silently."""
    text = open(doc).read()
    if begin not in text or end not in text:
        sys.exit("%s has no '%s' ... '%s' markers" % (doc, begin, end))
    before, rest = text.split(begin, 1)
    after = rest.split(end, 1)[1]
    with open(doc, "w") as f:
        f.write(before + "\n".join(lines) + after)


def machine_note():
    cpu = "unknown CPU"
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    return f"{cpu}, {os.cpu_count()} cores"
