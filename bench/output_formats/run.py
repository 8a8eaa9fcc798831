#!/usr/bin/python3
"""Frame writing, XDMF + HDF5 against VTU, on 2 ranks.

    /usr/bin/python3 bench/output_formats/run.py            (after scripts/build)
    /usr/bin/python3 bench/output_formats/run.py --sizes 8 --repeats 1   (quick)

The bench cantilever (bench/performance/cantilever.prm) in Q2 with
5k x k x k cells (k = 8: 70,227 dofs; k = 16: 525,987 dofs), 2 backward
Euler steps with a frame at every step (3 frames with the initial one), on
2 ranks with 1 assembly thread each, once with Output/Format = vtu and once
with xdmf, interleaved, --repeats times. Per frame: the wall time of the
writer (the 'output' section of timings.txt over its calls: cell fields,
patches and the files; the fastest repeat, as this machine's wall times
vary between identical runs), the number of files and their bytes (the
series index not counted). Writes the table into doc/output.md.
"""
import argparse
import os
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from vbe_bench import ROOT, VBE, machine_note, read_timings, replace_marked, vt  # noqa: E402

SCENE = os.path.join(ROOT, "bench", "performance", "cantilever.prm")
DOC = os.path.join(ROOT, "doc", "output.md")
RANKS = 2
BEGIN = "<!-- bench/output_formats/run.py: begin -->"
END = "<!-- bench/output_formats/run.py: end -->"


def one_run(k, fmt, out):
    sets = ["Mesh/Generator arguments=%d, %d, %d : 0, 0, 0 : 1, 0.2, 0.2 : true"
            % (5 * k, k, k), "Discretization/Finite element degree=2",
            "Discretization/Assembly threads=1", "Time/End time=0.02",
            "Output/Interval=1", "Output/Quiet=true", "Output/Format=" + fmt,
            "Output/Directory=" + out]
    command = vt.on_ranks(vt.vbe_command(VBE, "run", SCENE, sets), RANKS)
    done = vt.run(command, timeout=3600)
    if done.returncode != 0:
        sys.exit("benchmark run failed: %s\n%s" % (" ".join(command),
                                                    done.stderr))
    calls, seconds = read_timings(os.path.join(out, "timings.txt"))["output"]
    frames = sorted(f for f in os.listdir(out) if f.startswith("solution-"))
    size = sum(os.path.getsize(os.path.join(out, f)) for f in frames)
    return {"seconds": seconds / calls, "files": len(frames) / calls,
            "megabytes": size / calls / 1e6, "frames": calls}


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--sizes", default="8,16",
                        help="k of the 5k x k x k Q2 meshes")
    parser.add_argument("--repeats", type=int, default=2)
    args = parser.parse_args()
    sizes = [int(k) for k in args.sizes.split(",")]
    best = {}
    with tempfile.TemporaryDirectory() as work:
        for repeat in range(args.repeats):
            for k in sizes:
                for fmt in ("vtu", "xdmf"):
                    r = one_run(k, fmt, os.path.join(work, "%s_%d_%d"
                                                     % (fmt, k, repeat)))
                    key = (k, fmt)
                    if key not in best or r["seconds"] < best[key]["seconds"]:
                        best[key] = r
    rows = ["| dofs | format | s / frame | files / frame | MB / frame |",
            "|---|---|---|---|---|"]
    for k in sizes:
        dofs = 3 * (10 * k + 1) * (2 * k + 1) ** 2
        for fmt in ("vtu", "xdmf"):
            r = best[(k, fmt)]
            rows.append("| {:,} | {} | {:.3g} | {:g} | {:.3g} |".format(
                dofs, fmt, r["seconds"], r["files"], r["megabytes"]))
    note = ("Made by `/usr/bin/python3 bench/output_formats/run.py --sizes %s "
            "--repeats %d` on %s: %d ranks x 1 assembly thread, %d frames "
            "per run, the fastest of %d interleaved repeats."
            % (args.sizes, args.repeats, machine_note(), RANKS,
               best[(sizes[0], "vtu")]["frames"], args.repeats))
    replace_marked(DOC, BEGIN, END, [BEGIN, note, ""] + rows + [END])
    print("\n".join([note, ""] + rows))


if __name__ == "__main__":
    main()
