#!/usr/bin/python3
"""xdmf_output[_np2]: Output/Format = xdmf writes the frames of the VTU,
and ParaView's XDMF reader opens them.

The same short run of the default scene (frames every 2 steps) is made
with Format = vtu and with Format = xdmf, on 1 rank (and with --mpiexec
on 2). solution.xdmf is read with ParaView's own reader (vtkXdmfReader of
ParaView 5.11, unpacked by scripts/unpack_paraview: Debian's VTK 9.1 has
no XDMF reader, and python3-paraview cannot be installed beside
python3-vtk9), the VTU series with VTK's XML readers. Asserted:
- the same number of frames; the times of solution.xdmf are those of
  statistics.csv at the frames' steps to 1e-12 (and of solution.pvd to
  its 6 printed digits);
- per frame, the same field names, point count and cell count, and the
  same points and point values. VTU stores Float32 and HDF5 doubles: the
  doubles rounded to float32 must equal the VTU's numbers exactly (both
  are roundings of the same doubles). Points are unmerged (each cell's
  patch has its own copy of a shared vertex, carrying its cell's J), so
  both sets of rows (point, values) are sorted before comparing;
- one HDF5 file per frame, against one VTU per rank per frame (+ .pvtu);
- a run resumed from a checkpoint into the same folder writes the same
  solution.xdmf as the uninterrupted run, byte for byte;
- the output folder moved away mid-run: vbe exits 1 with one stderr line
  naming the HDF5 file it could not write (on every rank, no hang), and
  the moved folder's solution.xdmf names only frames that are whole
  (ParaView reads each) and no .tmp file is left;
- on 1 rank also Cook's membrane in triangles (2D, P1), frame by frame,
  and P2 triangles refused with one line (exit 2) and no output.
"""

import json
import os
import shutil
import subprocess
import sys
import time
import xml.etree.ElementTree as ElementTree

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import scene_common as sc  # noqa: E402

END_TIME = 0.06
INTERVAL = 2
PARAVIEW = os.environ.get("VBE_PARAVIEW_PREFIX", "/opt/vbe-paraview")


def read_xdmf_here(path, out):
    """Runs inside ParaView's Python path: every frame of path -> out.npz."""
    import numpy as np
    from vtkmodules.vtkIOXdmf2 import vtkXdmfReader
    from vtkmodules.vtkCommonExecutionModel import \
        vtkStreamingDemandDrivenPipeline as Pipeline
    from vtkmodules.util.numpy_support import vtk_to_numpy
    reader = vtkXdmfReader()
    reader.SetFileName(path)
    reader.UpdateInformation()
    times = reader.GetOutputInformation(0).Get(Pipeline.TIME_STEPS()) or ()
    arrays = {"times": np.array(times, dtype=float)}
    for k, t in enumerate(times):
        reader.UpdateTimeStep(t)
        grid = reader.GetOutputDataObject(0)
        arrays["%d/points" % k] = vtk_to_numpy(grid.GetPoints().GetData())
        arrays["%d/n_cells" % k] = np.array(grid.GetNumberOfCells())
        data = grid.GetPointData()
        for i in range(data.GetNumberOfArrays()):
            arrays["%d/field/%s" % (k, data.GetArrayName(i))] = \
                vtk_to_numpy(data.GetArray(i)).copy()
    np.savez(out, **arrays)


def read_xdmf(checker, path, work):
    """The frames of path as ParaView reads them: [(time, frame dict)]."""
    import numpy as np
    env = dict(os.environ)
    env["PYTHONPATH"] = os.path.join(PARAVIEW, "usr/lib/python3/dist-packages")
    env["LD_LIBRARY_PATH"] = os.path.join(PARAVIEW, "usr/lib/x86_64-linux-gnu")
    out = os.path.join(work, "xdmf_%d.npz" % abs(hash(path)))
    result = subprocess.run(
        [sys.executable, "-B", os.path.abspath(__file__), "--read-xdmf", path,
         "--out", out], env=env, capture_output=True, text=True, timeout=300)
    if result.returncode != 0:
        checker.fatal("ParaView's XDMF reader failed on %s:\n%s" %
                      (path, result.stderr[-3000:]))
    stored = np.load(out)
    frames = []
    for k, t in enumerate(stored["times"]):
        prefix = "%d/field/" % k
        frames.append((float(t), {
            "points": stored["%d/points" % k],
            "n_cells": int(stored["%d/n_cells" % k]),
            "fields": {key[len(prefix):]: stored[key] for key in stored.files
                       if key.startswith(prefix)}}))
    return frames


def read_vtu_series(directory):
    """The frames of solution.pvd, read by VTK: [(time, frame dict)]."""
    import vtk
    from vtk.util.numpy_support import vtk_to_numpy
    frames = []
    pvd = ElementTree.parse(os.path.join(directory, "solution.pvd"))
    for dataset in pvd.getroot().iter("DataSet"):
        name = os.path.join(directory, dataset.get("file"))
        reader = (vtk.vtkXMLPUnstructuredGridReader() if name.endswith(".pvtu")
                  else vtk.vtkXMLUnstructuredGridReader())
        reader.SetFileName(name)
        reader.Update()
        grid = reader.GetOutput()
        data = grid.GetPointData()
        frames.append((float(dataset.get("timestep")), {
            "points": vtk_to_numpy(grid.GetPoints().GetData()),
            "n_cells": grid.GetNumberOfCells(),
            "fields": {data.GetArrayName(i): vtk_to_numpy(data.GetArray(i))
                       for i in range(data.GetNumberOfArrays())}}))
    return frames


def sorted_rows(frame, names):
    """(point, values) per point as float32 rows, sorted."""
    import numpy as np
    columns = [frame["points"].reshape(len(frame["points"]), -1)]
    for name in names:
        values = frame["fields"][name]
        columns.append(values.reshape(len(values), -1))
    rows = np.hstack(columns).astype(np.float32)
    return rows[np.lexsort(rows.T[::-1])]


def compare_series(c, label, xdmf, vtu, stats, interval=INTERVAL):
    import numpy as np
    c.check(len(xdmf) == len(vtu) and len(xdmf) > 1,
            "%s: %d XDMF frames, %d VTU frames" % (label, len(xdmf), len(vtu)))
    frame_times = [float(r["time"]) for r in stats
                   if int(r["step"]) % interval == 0]
    c.check(len(frame_times) == len(xdmf) and all(
        sc.close(a, t, 1e-12, 1e-15) for a, (t, _) in zip(frame_times, xdmf)),
        "%s: XDMF times %s, statistics.csv at the frames %s"
        % (label, [t for t, _ in xdmf], frame_times))
    for k, ((tx, fx), (tv, fv)) in enumerate(zip(xdmf, vtu)):
        c.check(sc.close(tx, tv, 1e-5, 1e-12),
                "%s frame %d: time %r in XDMF, %r in the pvd" % (label, k, tx, tv))
        names = sorted(fx["fields"])
        if not c.check(names == sorted(fv["fields"]),
                       "%s frame %d: fields %s in XDMF, %s in VTU"
                       % (label, k, names, sorted(fv["fields"]))):
            continue
        if not c.check(len(fx["points"]) == len(fv["points"]) and
                       fx["n_cells"] == fv["n_cells"],
                       "%s frame %d: %d points, %d cells in XDMF; %d, %d in VTU"
                       % (label, k, len(fx["points"]), fx["n_cells"],
                          len(fv["points"]), fv["n_cells"])):
            continue
        # XDMF vectors have 3 components also in 2D, as VTU's do.
        a, b = sorted_rows(fx, names), sorted_rows(fv, names)
        if not c.check(a.shape == b.shape, "%s frame %d: rows %s vs %s"
                       % (label, k, a.shape, b.shape)):
            continue
        differ = int(np.count_nonzero(a != b))
        c.check(differ == 0, "%s frame %d: %d of %d numbers differ (largest "
                "difference %g)" % (label, k, differ, a.size,
                                    float(np.max(np.abs(a - b)))))
    print("%s: %d frames, fields %s, %d points each" %
          (label, len(xdmf), sorted(xdmf[0][1]["fields"]),
           len(xdmf[0][1]["points"])))


def count_frame_files(directory):
    return len([f for f in os.listdir(directory) if f.startswith("solution-")])


def check_formats(c, args, work, ranks):
    sets = ["Time/End time=%g" % END_TIME, "Output/Interval=%d" % INTERVAL,
            "Output/Quiet=true"]
    tag = "np%d" % ranks
    vtu, _ = sc.run_scene(c, args.vbe, args.scene, work, "vtu_" + tag, sets,
                          ranks=ranks, mpiexec=args.mpiexec)
    xdmf, _ = sc.run_scene(c, args.vbe, args.scene, work, "xdmf_" + tag,
                           sets + ["Output/Format=xdmf",
                                   "Output/Checkpoint interval=2"],
                           ranks=ranks, mpiexec=args.mpiexec)
    index = sc.require_file(c, os.path.join(xdmf, "solution.xdmf"))
    frames = read_xdmf(c, index, work)
    compare_series(c, tag, frames, read_vtu_series(vtu), sc.statistics(xdmf))
    n = len(frames)
    c.check(count_frame_files(xdmf) == n,
            "%s: %d solution-* files for %d XDMF frames (one .h5 each)"
            % (tag, count_frame_files(xdmf), n))
    per_frame = ranks + 1 if ranks > 1 else 1
    c.check(count_frame_files(vtu) == n * per_frame,
            "%s: %d VTU files, expected %d" % (tag, count_frame_files(vtu),
                                               n * per_frame))
    return xdmf


def check_resume(c, args, work, xdmf, ranks):
    """Resuming at step 4 rewrites the uninterrupted run's index."""
    with open(os.path.join(xdmf, "solution.xdmf")) as f:
        uninterrupted = f.read()
    checkpoint = os.path.join(xdmf, "checkpoints")
    names = sorted(n for n in os.listdir(checkpoint) if "partial" not in n)
    if not c.check(len(names) >= 2, "checkpoints: %s" % names):
        return
    command = sc.on_ranks(sc.vbe_command(args.vbe, "run", args.scene, [
        "Output/Directory=" + xdmf, "Time/End time=%g" % END_TIME,
        "Output/Interval=%d" % INTERVAL, "Output/Quiet=true",
        "Output/Format=xdmf", "Output/Checkpoint interval=2"]) +
        ["--resume", os.path.join(checkpoint, names[0])], ranks, args.mpiexec)
    result = sc.run(command, work)
    sc.require_success(c, result, "vbe run --resume " + names[0])
    with open(os.path.join(xdmf, "solution.xdmf")) as f:
        resumed = f.read()
    c.check(resumed == uninterrupted,
            "np%d: solution.xdmf after resuming from %s differs from the "
            "uninterrupted run's:\n%s\n---\n%s" % (ranks, names[0], resumed,
                                                   uninterrupted))


def check_folder_moved(c, args, work, ranks):
    """The output folder is moved away while the run writes frames."""
    out = os.path.join(work, "moved_np%d" % ranks)
    moved = out + "_away"
    command = sc.on_ranks(sc.vbe_command(args.vbe, "run", args.scene, [
        "Output/Directory=" + out, "Time/End time=1", "Output/Interval=1",
        "Output/Quiet=true", "Output/Format=xdmf"]), ranks, args.mpiexec)
    process = sc.spawn(command, work, stdout=subprocess.DEVNULL,
                       stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 120
    while time.time() < deadline and process.poll() is None and not (
            os.path.isfile(os.path.join(out, "solution-00002.h5"))):
        time.sleep(0.05)
    os.rename(out, moved)
    try:
        _, stderr = process.communicate(timeout=120)
    except subprocess.TimeoutExpired:
        process.kill()
        c.check(False, "np%d: vbe still running 120 s after its output "
                "folder was moved (a rank left waiting?)" % ranks)
        return
    lines = stderr.splitlines()
    if args.mpiexec:
        lines = sc.before_banner(lines)
    c.check(process.returncode == 1 and len(lines) == 1 and
            lines[0].startswith("vbe: error: cannot write") and
            ".h5" in lines[0],
            "np%d, folder moved: exit %r, stderr %r"
            % (ranks, process.returncode, stderr))
    stray = [f for f in os.listdir(moved) if f.endswith(".tmp")]
    c.check(not stray, "np%d: temporary files left: %s" % (ranks, stray))
    named = []
    tree = ElementTree.parse(os.path.join(moved, "solution.xdmf"))
    for item in tree.getroot().iter("DataItem"):
        named.append(item.text.strip().split(":")[0])
    for name in sorted(set(named)):
        c.check(os.path.isfile(os.path.join(moved, name)),
                "np%d: solution.xdmf names %s, which is missing" % (ranks, name))
    frames = read_xdmf(c, os.path.join(moved, "solution.xdmf"), work)
    c.check(len(frames) == len(set(named)) and len(frames) >= 3,
            "np%d: ParaView reads %d frames of the %d named"
            % (ranks, len(frames), len(set(named))))


def check_triangles(c, args, work):
    """2D (triangles, P1): the same frames; P2 simplices are refused (deal.II
    9.4's HDF5 writer crashes on them) with one line, before any output."""
    scene = os.path.join(args.parameters, "cooks_membrane_tri.prm")
    sets = ["Time/End time=0.2", "Output/Interval=1", "Output/Quiet=true"]
    vtu, _ = sc.run_scene(c, args.vbe, scene, work, "tri_vtu", sets)
    xdmf, _ = sc.run_scene(c, args.vbe, scene, work, "tri_xdmf",
                           sets + ["Output/Format=xdmf"])
    compare_series(c, "2D triangles",
                   read_xdmf(c, os.path.join(xdmf, "solution.xdmf"), work),
                   read_vtu_series(vtu), sc.statistics(xdmf), interval=1)
    out = os.path.join(work, "tri_p2_xdmf")
    result = sc.run(sc.vbe_command(args.vbe, "run", scene, sets + [
        "Output/Format=xdmf", "Discretization/Finite element degree=2",
        "Output/Directory=" + out]), work)
    lines = result.stderr.splitlines()
    c.check(result.returncode == 2 and len(lines) == 1 and
            "Output/Format" in lines[0] and not os.path.exists(out),
            "P2 triangles with xdmf: exit %d, stderr %r, %s written"
            % (result.returncode, result.stderr,
               "something" if os.path.exists(out) else "nothing"))


def main():
    if "--read-xdmf" in sys.argv:
        read_xdmf_here(sys.argv[sys.argv.index("--read-xdmf") + 1],
                       sys.argv[sys.argv.index("--out") + 1])
        return
    parser = sc.parser(__doc__, scene=True)  # parameters/default.prm
    parser.add_argument("--mpiexec")
    parser.add_argument("--parameters", required=True,
                        help="the shipped scenes' folder (parameters/)")
    args = sc.parse(parser)
    ranks = 2 if args.mpiexec else 1
    c, work = sc.begin("xdmf_output_np%d" % ranks, args)
    if not os.path.isdir(PARAVIEW):
        c.fatal("%s is missing: run scripts/setup (scripts/unpack_paraview)"
                % PARAVIEW)
    xdmf = check_formats(c, args, work, ranks)
    check_resume(c, args, work, xdmf, ranks)
    check_folder_moved(c, args, work, ranks)
    if ranks == 1:
        check_triangles(c, args, work)
    c.finish()


if __name__ == "__main__":
    main()
