"""Shared helpers of the benchmark scripts: run a scene with overrides and
read what it measured. Standard library only (Debian's /usr/bin/python3)."""
import csv
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
VBE = os.environ.get("VBE", os.path.join(ROOT, "build", "vbe"))


def run(scene, overrides, out_dir, ranks=1):
    """Runs `vbe run scene --set ...` into out_dir; returns (rows, timings)."""
    cmd = [VBE, "run", scene]
    for o in list(overrides) + [f"Output/Directory={out_dir}",
                                "Output/Quiet=true", "Output/Interval=0"]:
        cmd += ["--set", o]
    if ranks > 1:
        cmd = ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np",
               str(ranks)] + cmd
    done = subprocess.run(cmd, capture_output=True, text=True)
    if done.returncode not in (0, 1):
        sys.exit(f"benchmark run failed: {' '.join(cmd)}\n{done.stderr}")
    with open(os.path.join(out_dir, "statistics.csv")) as f:
        rows = list(csv.DictReader(f))
    return rows, read_timings(os.path.join(out_dir, "timings.txt")), done.returncode


def read_timings(path):
    """Section -> (calls, seconds) from a TimerOutput summary."""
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


def totals(rows):
    steps = rows[1:]
    return {
        "steps": len(steps),
        "newton": sum(int(r["newton_iterations"]) for r in steps),
        "linear": sum(int(r["linear_iterations"]) for r in steps),
        "retries": sum(int(r["retries"]) for r in steps),
        "wall": float(rows[-1]["wall_seconds"]),
    }


def keep_faster(best, key, result):
    """Keeps in best[key] the faster of the runs with exit code 0 (by
    'seconds_per_step'); a failed run only while nothing has succeeded.
    The benches repeat runs interleaved because this machine's wall times
    vary by tens of percent."""
    old = best.get(key)
    if old is None or (result["rc"] == 0 and (
            old["rc"] != 0 or result["seconds_per_step"] < old["seconds_per_step"])):
        best[key] = result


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
