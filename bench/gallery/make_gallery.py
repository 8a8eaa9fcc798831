#!/usr/bin/python3
"""Gallery of the shipped scenes: runs each scene, renders its last frame.

    /usr/bin/python3 bench/gallery/make_gallery.py                  # all scenes
    /usr/bin/python3 bench/gallery/make_gallery.py parameters/default.prm

Every scene in parameters/*.prm and parameters/hard/*.prm is run as shipped
(`vbe run`, one at a time) into a scratch directory; the last frame of its
solution.pvd is drawn deformed (displacement at scale 1), coloured by the von
Mises stress (else |displacement|), over the grey undeformed outline, into
doc/gallery/<name>.png (hard cases as hard_<name>.png); doc/gallery.md gets
one section per scene (rendering some scenes replaces only their sections).
A run that fails is drawn from its last written frame, the failure noted.
A scene with a Contact section gets its obstacles drawn at the frame's time
(planes as a hatched line in 2D, a grey patch in 3D; spheres as a circle or
a grey ball) and its last min_distance and contact_force in the text, and
the frame's contact fields as arrows at the nodes, drawn over everything:
contact_force in red, friction_force in blue over it, both at one scale
(the longest arrow 0.08 of the diagonal of the bodies' box), with the largest
force and the largest contact_pressure (contact_forces.csv,
doc/contact.md) in the text.

Debian's python3-vtk9 is built for X only (vtkXOpenGLRenderWindow, no OSMesa
or EGL): off-screen rendering without $DISPLAY aborts, so the script then
re-runs itself under xvfb-run (Mesa's software GL). It installs python3-vtk9,
xvfb and xauth with apt-get when they are missing.
"""
import argparse
import glob
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
import xml.etree.ElementTree as ET

try:
    import numpy as np
    import vtk
    from vtk.util import numpy_support as ns
except ImportError:  # installed by ensure_renderer(), which then re-runs us
    vtk = None

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
# vbe_bench.run() does not fit: it forces Output/Interval=0 and exits on a
# crash; the gallery wants the shipped frames and a picture of any failure.
from vbe_bench import ROOT, VBE, vt  # noqa: E402

DOC = os.path.join(ROOT, "doc", "gallery.md")
PNG_DIR = os.path.join(ROOT, "doc", "gallery")
COMMAND = "/usr/bin/python3 bench/gallery/make_gallery.py"
SIZE = (1000, 700)
XVFB_MARK = "VBE_GALLERY_XVFB"  # set in the re-run under xvfb-run
# viridis at five stops: perceptually uniform, readable in grey print
VIRIDIS = [(0.0, (0.267, 0.005, 0.329)), (0.25, (0.229, 0.322, 0.546)),
           (0.5, (0.128, 0.567, 0.551)), (0.75, (0.369, 0.789, 0.383)),
           (1.0, (0.993, 0.906, 0.144))]


def ensure_renderer(argv):
    """Installs what is missing; re-runs this script in Xvfb without a display
    (or plainly after an install, so that the imports above succeed)."""
    headless = not os.environ.get("DISPLAY") and not os.environ.get(XVFB_MARK)
    missing = [] if vtk else ["python3-vtk9"]
    if headless and not (shutil.which("xvfb-run") and shutil.which("xauth")):
        missing += ["xvfb", "xauth"]
    if missing:
        print("installing " + " ".join(missing) + " with apt-get", flush=True)
        env = dict(os.environ, DEBIAN_FRONTEND="noninteractive")
        subprocess.run(["apt-get", "update", "-q"], env=env, stdout=subprocess.DEVNULL)
        subprocess.run(["apt-get", "install", "-y", "-q", "--no-install-recommends"]
                       + missing, env=env, check=True, stdout=subprocess.DEVNULL)
    if not headless and not missing:
        return
    cmd = [sys.executable, os.path.abspath(__file__)] + argv
    if headless:
        cmd = ["xvfb-run", "-a", "-s", "-screen 0 1280x1024x24"] + cmd
    env = dict(os.environ, **({XVFB_MARK: "1"} if headless else {}))
    sys.exit(subprocess.run(cmd, env=env).returncode)


def gallery_name(scene):
    stem = os.path.splitext(os.path.basename(scene))[0]
    parent = os.path.basename(os.path.dirname(os.path.abspath(scene)))
    return "hard_" + stem if parent == "hard" else stem


def shown_path(scene):
    """Relative to the repository; a scene elsewhere by its name only (no
    machine's paths in the doc)."""
    rel = os.path.relpath(scene, ROOT)
    return os.path.basename(scene) if rel.startswith("..") else rel


def header(scene):
    """The first paragraph of the scene's comment header, as one line."""
    lines = []
    with open(scene) as f:
        for line in f:
            text = line[1:].strip() if line.startswith("#") else ""
            if not text:
                break
            lines.append(text)
    return " ".join(lines)


def describe(scene):
    """The first sentence, or two if the first is short."""
    sentences = re.split(r"(?<!i\.e\.)(?<!e\.g\.)(?<=\.)\s+", header(scene))
    if len(sentences) > 1 and len(sentences[0]) < 120:
        return sentences[0] + " " + sentences[1]
    return sentences[0]


def length_unit(scene):
    """vbe has no units: SI unless the header says 'lengths in mm' (then the
    moduli, and so the stresses, are in N/mm^2 = MPa)."""
    return "mm" if re.search(r"lengths in mm\b", header(scene)) else "m"


def run_scene(vbe, scene, out_dir):
    """`vbe run` as shipped; returns (exit code, seconds, last error line)."""
    done = vt.run(vt.vbe_command(vbe, "run", os.path.relpath(scene, ROOT),
                                 vt.output_sets(out_dir, interval=None)), ROOT)
    errors = [l for l in (done.stderr + done.stdout).splitlines() if l.strip()]
    message = errors[-1].replace(out_dir, "<output>") if errors else ""
    message = message.replace(os.path.relpath(scene, ROOT), shown_path(scene))
    return done.returncode, done.seconds, message


def last_frame(out_dir):
    """(time, files) of the last step in solution.pvd (all parts under MPI)."""
    pvd = os.path.join(out_dir, "solution.pvd")
    if os.path.exists(pvd):
        steps = {}
        for ds in ET.parse(pvd).getroot().iter("DataSet"):
            steps.setdefault(float(ds.get("timestep")), []).append(
                os.path.join(out_dir, ds.get("file")))
        if steps:
            return max(steps), steps[max(steps)]
    # no .pvd (a crash before it was written): the newest file, time unknown
    return None, sorted(glob.glob(os.path.join(out_dir, "solution-*.*vtu")))[-1:]


def split_top(text, sep):
    """text split at sep outside parentheses (muparser calls take commas)."""
    parts, depth, start = [], 0, 0
    for i, ch in enumerate(text):
        depth += ch == "("
        depth -= ch == ")"
        if ch == sep and depth == 0:
            parts.append(text[start:i])
            start = i + 1
    return [p.strip() for p in parts + [text[start:]]]


def evaluate(expression, t):
    """A muparser expression of the Contact section at time t (vbe evaluates
    them at the origin, so x = y = z = 0)."""
    names = {n: getattr(math, n) for n in (
        "sin", "cos", "tan", "asin", "acos", "atan", "sinh", "cosh", "tanh",
        "exp", "log", "log10", "sqrt", "floor", "ceil")}
    names.update(pi=math.pi, e=math.e, abs=abs, min=min, max=max, ln=math.log,
                 log2=math.log2, t=t, x=0.0, y=0.0, z=0.0)
    return float(eval(expression.replace("^", "**"), {"__builtins__": {}}, names))


def obstacles(out_dir, t):
    """The obstacles of the run (its parameters.prm) at time t: a list of
    ('plane', unit normal, offset) and ('sphere', centre, radius); [] when the
    scene has none or an expression is beyond this small evaluator."""
    text, section = "", None
    try:
        with open(os.path.join(out_dir, "parameters.prm")) as f:
            for line in f:
                words = line.split()
                if words[:1] == ["subsection"]:
                    section = " ".join(words[1:])
                elif section == "Contact" and line.strip().startswith("set Obstacles"):
                    text = line.split("=", 1)[1].strip()
    except OSError:
        return []
    found = []
    try:
        for item in split_top(text, ";") if text else []:
            kind, rest = [p.strip() for p in item.split(":", 1)]
            first, second = [p.strip() for p in rest.split("|", 1)]
            if kind == "plane":
                n = np.array([float(v) for v in split_top(first, ",")])
                found.append(("plane", n / np.linalg.norm(n), evaluate(second, t or 0.0)))
            elif kind == "sphere":
                c = np.array([evaluate(v, t or 0.0) for v in split_top(first, ",")])
                found.append(("sphere", c, float(second)))
    except (ValueError, SyntaxError, NameError, TypeError, ZeroDivisionError) as e:
        print(f"  obstacles not drawn ({e}): {text}")
        return []
    return found


def as3(v):
    return np.concatenate([v, np.zeros(3 - len(v))])


def polyline_data(segments):
    """vtkPolyData of line segments [(p, q), ...] (3D points)."""
    points = np.array([p for segment in segments for p in segment], dtype=float)
    cells = np.arange(len(points)).reshape(-1, 2)
    data = make("vtkPolyData", Points=vtk.vtkPoints(), Lines=vtk.vtkCellArray())
    data.GetPoints().SetData(vtk_array(points))
    data.GetLines().SetData(vtk_array(np.arange(0, cells.size + 1, 2), id_type=True),
                            vtk_array(cells.ravel(), id_type=True))
    return data


def obstacle_shapes(found, flat, points):
    """(line data, surface data) of the obstacles, sized to the body's points
    (the deformed and the undeformed shape) plus a margin."""
    size = max(np.ptp(points, axis=0).max(), 1e-12)
    lines_out, surfaces = [], []
    for kind, a, b in found:
        if kind == "plane" and flat:
            n, tangent = as3(a), np.array([-a[1], a[0], 0.0])
            along = points @ tangent
            s0, s1 = along.min() - 0.15 * size, along.max() + 0.15 * size
            base = n * b
            segments = [(base + s0 * tangent, base + s1 * tangent)]
            h = 0.04 * size  # hatching on the obstacle's side (n . x < offset)
            for s in np.arange(s0, s1 - 0.5 * h, h):
                p = base + s * tangent
                segments.append((p, p - h * n + h * tangent))
            lines_out.append(polyline_data(segments))
        elif kind == "plane":
            n = a
            helper = np.eye(3)[np.argmin(np.abs(n))]
            e1 = np.cross(n, helper)
            e1 /= np.linalg.norm(e1)
            e2 = np.cross(n, e1)
            c1, c2 = points @ e1, points @ e2
            r1 = (c1.min() - 0.15 * size, c1.max() + 0.15 * size)
            r2 = (c2.min() - 0.15 * size, c2.max() + 0.15 * size)
            corners = [n * b + u * e1 + v * e2 for u, v in
                       ((r1[0], r2[0]), (r1[1], r2[0]), (r1[1], r2[1]), (r1[0], r2[1]))]
            patch = make("vtkPlaneSource", Origin=tuple(corners[0]),
                         Point1=tuple(corners[1]), Point2=tuple(corners[3]),
                         Resolution=(8, 8))
            patch.Update()
            surfaces.append(patch.GetOutput())
            lines_out.append(polyline_data(
                [(corners[i], corners[(i + 1) % 4]) for i in range(4)]))
        elif flat:
            centre = as3(a)
            angles = np.linspace(0, 2 * np.pi, 97)
            ring = [centre + b * np.array([math.cos(x), math.sin(x), 0.0]) for x in angles]
            lines_out.append(polyline_data(list(zip(ring[:-1], ring[1:]))))
        else:
            ball = make("vtkSphereSource", Center=tuple(a), Radius=b,
                        ThetaResolution=48, PhiResolution=24)
            ball.Update()
            surfaces.append(ball.GetOutput())
    return lines_out, surfaces


def last_contact(out_dir):
    """(min_distance, contact_force, body forces) of the last row of
    statistics.csv, or None when the run has no contact term; the body
    forces, with contact between bodies, are (body, the surface term's
    resultant on it) of the last step of body_forces.csv, else []."""
    try:
        row = vt.read_rows(os.path.join(out_dir, "statistics.csv"))[-1]
        d = float(row["min_distance"])
        bodies = []
        path = os.path.join(out_dir, "body_forces.csv")
        if os.path.exists(path):
            rows = vt.read_rows(path)
            bodies = [(r["body"], [float(r[k]) for k in ("fx", "fy", "fz")
                                   if k in r])
                      for r in rows if r["step"] == rows[-1]["step"]]
        return None if d < 0 else (d, float(row["contact_force"]), bodies)
    except (OSError, KeyError, IndexError, ValueError):
        return None


FORCE_FIELDS = (("contact_force", (0.9, 0.05, 0.05)),
                ("friction_force", (0.05, 0.3, 1.0)))


def force_arrows(grid):
    """(shafts, heads, colour) per contact field of the frame and the
    largest contact force: an arrow from each node with a force (on the
    deformed shape) along it, the longest 0.08 of the bodies' diagonal; the
    shafts are lines and the heads of one size (at most 0.4 of the arrow),
    so that a short arrow stays visible."""
    data = grid.GetPointData()
    if not data.HasArray("contact_force"):
        return [], 0.0
    x = ns.vtk_to_numpy(grid.GetPoints().GetData()) + \
        ns.vtk_to_numpy(data.GetArray("displacement"))
    forces = {name: ns.vtk_to_numpy(data.GetArray(name)).astype(float)
              for name, _ in FORCE_FIELDS if data.HasArray(name)}
    largest = max(np.linalg.norm(f, axis=1).max() for f in forces.values())
    if largest <= 0:
        return [], 0.0
    diagonal = np.linalg.norm(np.ptp(x, axis=0))
    scale, head = 0.08 * diagonal / largest, 0.012 * diagonal
    cone = make("vtkConeSource", Height=1.0, Radius=0.3, Resolution=16,
                Center=(-0.5, 0, 0))  # its tip at the origin, along +x
    cone.Update()
    arrows = []
    for name, colour in FORCE_FIELDS:
        if name not in forces:
            continue
        f = forces[name]
        length = np.linalg.norm(f, axis=1)
        shown = length > 1e-3 * largest
        if not shown.any():
            continue
        tips = x[shown] + scale * f[shown]
        shafts = polyline_data(list(zip(x[shown], tips)))
        points = make("vtkPolyData", Points=vtk.vtkPoints())
        points.GetPoints().SetData(vtk_array(tips))
        points.GetPointData().SetVectors(vtk_array(f[shown], "force"))
        points.GetPointData().SetScalars(vtk_array(
            np.minimum(head, 0.4 * scale * length[shown]), "size"))
        heads = apply("vtkGlyph3D", points, "SetVectorModeToUseVector",
                      "SetScaleModeToScaleByScalar", "OrientOn",
                      ScaleFactor=1.0, SourceData=cone.GetOutput())
        arrows.append((shafts, heads, colour))
    return arrows, float(np.linalg.norm(forces["contact_force"], axis=1).max())


def largest_pressure(out_dir):
    """The largest max_pressure of the last step of contact_forces.csv."""
    try:
        rows = vt.read_rows(os.path.join(out_dir, "contact_forces.csv"))
        return max(float(r["max_pressure"]) for r in rows
                   if r["step"] == rows[-1]["step"])
    except (OSError, KeyError, IndexError, ValueError):
        return None


def configure(obj, *calls, **settings):
    """Calls obj.<call>() for each call and obj.Set<key>(value) (a tuple:
    the arguments) for each setting, in order; returns obj."""
    for call in calls:
        getattr(obj, call)()
    for key, value in settings.items():
        getattr(obj, "Set" + key)(*(value if isinstance(value, tuple) else (value,)))
    return obj


def make(name, *calls, **settings):
    return configure(getattr(vtk, name)(), *calls, **settings)


def apply(name, data, *calls, **settings):
    """The output of the filter vtk.<name> on data. (Data, not connections:
    a connection does not keep its producer alive in Python.)"""
    algorithm = make(name, *calls, **settings)
    algorithm.SetInputData(data)
    algorithm.Update()
    return algorithm.GetOutput()


def warp(data):
    return apply("vtkWarpVector", data, ScaleFactor=1.0,
                 InputArrayToProcess=(0, 0, 0, 0, "displacement"))


def vtk_array(values, name=None, id_type=False):
    array = ns.numpy_to_vtk(np.ascontiguousarray(values), deep=1,
                            array_type=vtk.VTK_ID_TYPE if id_type else None)
    if name:
        array.SetName(name)
    return array


def read_grid(files):
    """The frame with the cell fields on the cells and coincident points
    merged. deal.II writes every cell as a patch with its own points and the
    cell fields as point data constant on the patch: without the merge the
    surface filter would return every face of every cell."""
    pieces = []
    for name in files:
        reader = make("vtkXMLPUnstructuredGridReader" if name.endswith(".pvtu")
                      else "vtkXMLUnstructuredGridReader", FileName=name)
        reader.Update()
        pieces.append(apply("vtkPointDataToCellData", reader.GetOutput(),
                            "PassPointDataOn"))
    grid = vtk.vtkUnstructuredGrid()
    merge = make("vtkMergeCells", "MergeDuplicatePointsOn", UnstructuredGrid=grid,
                 PointMergeTolerance=0, TotalNumberOfDataSets=len(pieces),
                 TotalNumberOfPoints=sum(p.GetNumberOfPoints() for p in pieces),
                 TotalNumberOfCells=sum(p.GetNumberOfCells() for p in pieces))
    for piece in pieces:
        merge.MergeDataSet(piece)
    merge.Finish()
    return grid


def colour_field(grid, length):
    """Adds the cell array 'shown' in a readable unit; returns its title."""
    cells = grid.GetCellData()
    if cells.HasArray("von_mises"):
        values = ns.vtk_to_numpy(cells.GetArray("von_mises")).astype(float)
        values *= 1e6 if length == "mm" else 1.0  # in Pa
        label, unit, scale = "von Mises stress", "Pa", 1.0
        for factor, prefix in ((1e9, "G"), (1e6, "M"), (1e3, "k")):
            if values.max() >= factor:  # the bar then reads 1 to 999
                unit, scale = prefix + "Pa", factor
                break
    else:
        values = np.linalg.norm(ns.vtk_to_numpy(cells.GetArray("displacement")), axis=1)
        label, unit, scale = "|displacement| (cell mean)", length, 1.0
    cells.AddArray(vtk_array(values / scale, "shown"))
    return f"{label} [{unit}]"


def bilinear_refine(poly, n=6):
    """Every quad as n x n quads, points and displacement interpolated
    bilinearly: a warped Q1 face is a saddle, which VTK would draw as two
    triangles folded along a diagonal (the extreme twist turns 90 degrees
    per element). The sub-quads keep their parent's 'shown'."""
    offsets = ns.vtk_to_numpy(poly.GetPolys().GetOffsetsArray())
    if not np.all(np.diff(offsets) == 4):
        return poly  # not all quads: drawn as they are
    quads = ns.vtk_to_numpy(poly.GetPolys().GetConnectivityArray()).reshape(-1, 4)
    s, t = [x.ravel() for x in np.meshgrid(*[np.linspace(0, 1, n + 1)] * 2,
                                           indexing="ij")]
    weights = np.stack([(1 - s) * (1 - t), s * (1 - t), s * t, (1 - s) * t], axis=1)

    def interpolate(array):
        values = ns.vtk_to_numpy(array)[quads]
        return np.einsum("mc,qck->qmk", weights, values).reshape(-1, 3)

    base = (np.arange(n)[:, None] * (n + 1) + np.arange(n)[None, :]).ravel()
    local = np.stack([base, base + n + 1, base + n + 2, base + 1], axis=1)
    connectivity = (np.arange(len(quads))[:, None, None] * (n + 1) ** 2 + local).ravel()
    out = make("vtkPolyData", Points=vtk.vtkPoints(), Polys=vtk.vtkCellArray())
    out.GetPoints().SetData(vtk_array(interpolate(poly.GetPoints().GetData())))
    out.GetPolys().SetData(vtk_array(np.arange(0, connectivity.size + 1, 4), id_type=True),
                           vtk_array(connectivity, id_type=True))
    out.GetPointData().AddArray(vtk_array(
        interpolate(poly.GetPointData().GetArray("displacement")), "displacement"))
    out.GetCellData().AddArray(vtk_array(np.repeat(ns.vtk_to_numpy(
        poly.GetCellData().GetArray("shown")), n * n), "shown"))
    return out


def lookup_table(lo, hi):
    lo = 0.0 if 0 <= lo < 1e-6 * hi else lo  # round-off of zero reads 0
    if hi - lo < 1e-9 * max(abs(hi), 1.0):  # a constant field: widen the bar
        lo, hi = max(0.0, lo - 0.5), hi + 0.5
    ctf = vtk.vtkColorTransferFunction()
    for x, rgb in VIRIDIS:
        ctf.AddRGBPoint(lo + x * (hi - lo), *rgb)
    lut = make("vtkLookupTable", NumberOfTableValues=256, Range=(lo, hi))
    for i in range(256):
        lut.SetTableValue(i, *ctf.GetColor(lo + (hi - lo) * i / 255), 1.0)
    return lut


def lines(data, colour, width):
    actor = make("vtkActor", Mapper=make("vtkPolyDataMapper", "ScalarVisibilityOff",
                                         InputData=data))
    configure(actor.GetProperty(), Color=colour, LineWidth=width)
    return actor


def text(words, x, y, size, colour=(0, 0, 0), bold=False):
    actor = make("vtkTextActor", Input=words, DisplayPosition=(x, y))
    configure(actor.GetTextProperty(), FontSize=size, Color=colour, Bold=bold)
    return actor


def colour_bar(lut, title):
    """A horizontal bar, labels under it; the bar's own title collides with
    horizontal labels, so the title is a separate text above it."""
    lo, hi = lut.GetRange()
    # enough digits that the five labels differ (a nearly uniform field, as
    # in a frictionless squeeze, would read 44.2 five times with %.3g)
    digits = 3 + max(0, math.ceil(math.log10(max(abs(lo), abs(hi)) / (hi - lo) * 4)) - 2) \
        if hi > lo and max(abs(lo), abs(hi)) > 0 else 3
    bar = make("vtkScalarBarActor", "SetOrientationToHorizontal",
               "SetTextPositionToPrecedeScalarBar", "UnconstrainedFontSizeOn",
               LookupTable=lut, NumberOfLabels=5, LabelFormat=f"%.{digits}g",
               Position=(0.25, 0.02), Position2=(0.5, 0.14), BarRatio=0.3)
    configure(bar.GetLabelTextProperty(), Color=(0, 0, 0), FontSize=16,
              Italic=False, Shadow=False)
    heading = text(title, SIZE[0] // 2, 112, 18, bold=True)
    heading.GetTextProperty().SetJustificationToCentered()
    return [bar, heading]


def render(grid, png, length, heading, note, failed, found=()):
    """Deformed surface coloured by the field over the undeformed outline,
    with the obstacles `found` (see obstacles()); returns the title of the
    field."""
    title = colour_field(grid, length)
    flat = grid.GetBounds()[5] - grid.GetBounds()[4] < 1e-12  # a 2D scene
    surface = apply("vtkDataSetSurfaceFilter", grid)
    deformed = apply("vtkPolyDataNormals", warp(bilinear_refine(surface)),
                     "SplittingOff")  # smooth shading within each face
    deformed.GetCellData().SetActiveScalars("shown")
    lut = lookup_table(*grid.GetCellData().GetArray("shown").GetRange())
    body = make("vtkActor", Mapper=make(
        "vtkPolyDataMapper", "SetScalarModeToUseCellData", "UseLookupTableScalarRangeOn",
        InputData=deformed, LookupTable=lut))
    configure(body.GetProperty(), Ambient=0.35, Diffuse=0.7)  # colours stay readable
    # the cell edges (straight on a bilinear face) show twist, shear, necking
    edges = warp(apply("vtkExtractEdges", surface))
    mesh = lines(edges, (0.15, 0.15, 0.15), 0.6)
    # the undeformed shape: its feature edges in grey (a translucent skin
    # greyed the colours of the bodies that end near their rest shape)
    outline = apply("vtkFeatureEdges", surface, "ManifoldEdgesOff",
                    "NonManifoldEdgesOff", FeatureAngle=30)
    reference = lines(outline, (0.45, 0.45, 0.45), 1.5)
    body_points = np.vstack([ns.vtk_to_numpy(d.GetPoints().GetData())
                             for d in (edges, outline)])
    walls, solids = obstacle_shapes(found, flat, body_points)
    wall_actors = [lines(w, (0.1, 0.1, 0.1), 2.5) for w in walls]
    solid_actors = []
    for solid in solids:
        actor = make("vtkActor", Mapper=make("vtkPolyDataMapper", "ScalarVisibilityOff",
                                             InputData=solid))
        configure(actor.GetProperty(), Color=(0.8, 0.8, 0.82), Ambient=0.5, Diffuse=0.5)
        solid_actors.append(actor)

    arrows, largest = force_arrows(grid)
    # the arrows in a layer of their own, over the bodies and obstacles
    overlay = make("vtkRenderer", "InteractiveOff", Layer=1)
    arrow_actors = []
    for shafts, heads, colour in arrows:
        field = [lines(shafts, colour, 2.0), make("vtkActor", Mapper=make(
            "vtkPolyDataMapper", "ScalarVisibilityOff", InputData=heads))]
        configure(field[1].GetProperty(), Color=colour, Ambient=0.6, Diffuse=0.5)
        arrow_actors.append(field)
        for actor in field:
            overlay.AddActor(actor)

    renderer = make("vtkRenderer", Background=(1, 1, 1))
    vtk.vtkLightKit().AddLightsToRenderer(renderer)  # key, fill and back light
    for prop in solid_actors + wall_actors + [reference, body, mesh] + colour_bar(lut, title) + [
            text(heading, 15, SIZE[1] - 35, 22, bold=True),
            text(note, 15, SIZE[1] - 62, 16, (0.75, 0, 0) if failed else (0.2,) * 3)]:
        renderer.AddViewProp(prop)
    if arrows:
        renderer.AddViewProp(text(
            "arrows: contact force at the nodes (red), friction (blue); longest "
            f"{largest:.3g} {'N/m' if flat else 'N'}", 15, SIZE[1] - 86, 16,
            (0.6, 0.05, 0.05)))
    toward_camera = place_camera(renderer.GetActiveCamera(), flat,
                                 [edges, outline] + walls + solids)
    # the edges lie on the faces (in 2D the outline too); polygon offsets left
    # some hidden, a shift towards the camera (invisible in a parallel
    # projection) does not
    mesh.SetPosition(*(2 * toward_camera))
    reference.SetPosition(*toward_camera)
    for actor in wall_actors:  # a 2D obstacle line lies in the body's plane
        actor.SetPosition(*(3 * toward_camera))
    renderer.ResetCameraClippingRange()
    near, far = renderer.GetActiveCamera().GetClippingRange()
    renderer.GetActiveCamera().SetClippingRange(0.5 * near, 2 * far)  # the arrows
    # friction in front of the contact forces, which would hide it (a shift
    # towards the camera, invisible in a parallel projection)
    for field in arrow_actors[1:]:
        for actor in field:
            actor.SetPosition(*(50 * toward_camera))
    overlay.SetActiveCamera(renderer.GetActiveCamera())

    window = make("vtkRenderWindow", OffScreenRendering=1, Size=SIZE, MultiSamples=8,
                  NumberOfLayers=2)
    window.AddRenderer(renderer)
    window.AddRenderer(overlay)
    window.Render()
    grab = make("vtkWindowToImageFilter", "ReadFrontBufferOff", Input=window)
    writer = make("vtkPNGWriter", FileName=png)
    writer.SetInputConnection(grab.GetOutputPort())
    writer.Write()
    window.Finalize()
    return title


def place_camera(camera, flat, shapes):
    """Straight on for 2D; for 3D from the front (-y), right and above, so
    that a sag in -z, a stretch along x and a twist about x all show.
    Parallel projection, scaled so that the points of the shapes fill the
    picture between the heading and the colour bar. Returns a shift of one
    pixel towards the camera."""
    points = np.vstack([ns.vtk_to_numpy(s.GetPoints().GetData()) for s in shapes])
    centre = (points.min(axis=0) + points.max(axis=0)) / 2
    direction = np.array((0, 0, 1.0) if flat else (0.55, -1.0, 0.6))
    direction /= np.linalg.norm(direction)
    up = np.array((0, 1.0, 0) if flat else (0, 0, 1.0))
    up -= up.dot(direction) * direction
    up /= np.linalg.norm(up)
    right = np.cross(direction, up)
    along_right, along_up = (points - centre) @ right, (points - centre) @ up
    # free pixels: 30 at the sides, 80 for the heading, 145 for the bar
    px_per_unit = min((SIZE[0] - 60) / (np.ptp(along_right) or 1.0),
                      (SIZE[1] - 225) / (np.ptp(along_up) or 1.0))
    focal = (centre + right * (along_right.max() + along_right.min()) / 2
             + up * (along_up.max() + along_up.min()) / 2
             - up * (145 - 80) / 2 / px_per_unit)
    configure(camera, "ParallelProjectionOn", FocalPoint=tuple(focal),
              Position=tuple(focal + direction * 10 * (np.ptp(points) + 1)),
              ViewUp=tuple(up), ParallelScale=SIZE[1] / 2 / px_per_unit)
    return direction / px_per_unit


def section(name, scene, rc, seconds, message, frame_time, title, max_u, length,
            found=(), contact=None, flat=False, pressure=None):
    """The markdown section of one scene."""
    rel = shown_path(scene)
    when = f"t = {frame_time:g} s" if frame_time is not None else "time unknown"
    text_lines = [
        f"## {name}", "", f"![{name}](gallery/{name}.png)", "", describe(scene), "",
        f"`{rel}`, run unchanged ({seconds:.1f} s). Shown: {title} on the deformed "
        f"shape (displacement at scale 1, max |u| = {max_u:.3g} {length}) of the last "
        f"written frame, {when}; grey: the undeformed shape."]
    if found:
        drawn = {"plane": "a black line hatched on the obstacle's side" if flat else
                 "a grey patch", "sphere": "a black circle" if flat else "a grey ball"}
        counts = {k: sum(1 for f in found if f[0] == k) for k in ("plane", "sphere")}
        text_lines[-1] += " The obstacles at that time: " + " and ".join(
            (f"{n} {k}s (each {drawn[k]})" if n > 1 else f"a {k} ({drawn[k]})")
            for k, n in counts.items() if n) + "."
    if contact:
        force_unit = "N/m" if flat else "N"
        line = f" Last step: min distance {contact[0]:.3g} {length}"
        if not contact[2]:
            line += (f", contact force {contact[1]:.3g} {force_unit} "
                     "(statistics.csv, doc/contact.md).")
        else:
            if found:
                line += (f", contact force {contact[1]:.3g} {force_unit} from "
                         "the obstacles (statistics.csv)")
            line += ("; the contact force of the other bodies on each body "
                     "(body_forces.csv): " + "; ".join(
                         f"{b}: (" + ", ".join(f"{x:.4g}" for x in f) + f") {force_unit}"
                         for b, f in contact[2]) + " (doc/contact.md).")
        text_lines[-1] += line
    if pressure == 0:
        text_lines[-1] += (" No node is in contact at the last step (contact_force "
                           "is zero: no arrows).")
    elif pressure is not None:
        text_lines[-1] += (
            " Arrows: the contact force at each node of that frame (red, the "
            "VTU field contact_force) and the friction force (blue, "
            "friction_force) at one scale; largest contact pressure "
            f"{pressure:.3g} Pa (contact_forces.csv).")
    if rc != 0:
        text_lines += ["", f"**The run failed** (exit code {rc}): `{message}`"]
    text_lines += ["", f"Made by `{COMMAND} {rel}` (or without arguments, all scenes).", ""]
    return "\n".join(text_lines)


def write_doc(sections, order):
    """Merges the new sections into doc/gallery.md, in shipped order."""
    old = {}
    if os.path.exists(DOC):
        with open(DOC) as f:
            for part in re.split(r"^(?=## )", f.read(), flags=re.M)[1:]:
                old[part.split("\n", 1)[0][3:].strip()] = part.rstrip() + "\n"
    old.update(sections)
    names = [n for n in order if n in old] + [n for n in sections if n not in order]
    total = sum(float(m) for n in names for m in
                re.findall(r"run unchanged \(([\d.]+) s\)", old[n]))
    head = ("# Gallery\n\n"
            "The last frame of every shipped scene (`parameters/*.prm`; the hard "
            "cases of `parameters/hard/*.prm` as `hard_*`), each run as shipped "
            "with `vbe run`, drawn on its deformed shape and coloured by the "
            "cell-averaged von Mises stress of the Cauchy stress (`von_mises` in "
            "the VTU files). Thin dark lines: the cells of the output (a Q2 "
            "element is written as 2 x 2 (x 2) cells). Units: m and Pa, or mm and "
            "MPa (shown in kPa) where the scene says so. The compare scenes run as "
            "plain scenes (Newton + KLU, as the files set them), not through "
            "`vbe compare`. Scenes with contact (`contact_*`) also show their rigid "
            "obstacles where they are at that time, and the contact force at each "
            "node as arrows (red; friction blue).\n\n"
            f"Made by `{COMMAND}` (all scenes; their runs, timed below, take "
            f"{total:.0f} s together on 2 cores), or `... make_gallery.py "
            "SCENE.prm ...` for some scenes.\n\n"
            "Rendering needs an X display. Debian's python3-vtk9 is built for X "
            "only (no OSMesa or EGL), so rendering off screen without one aborts "
            "(\"bad X server connection\"). The script takes care of it: without "
            "`$DISPLAY` it re-runs itself under `xvfb-run -a` (a virtual X "
            "server; Mesa's software OpenGL draws), and it installs what is "
            "missing (python3-vtk9; on a headless machine also xvfb and xauth) "
            "with apt-get, which needs root (elsewhere, have them installed "
            "first). Starting it as `xvfb-run -a /usr/bin/python3 "
            "bench/gallery/make_gallery.py` does the same by hand. Opening the "
            "`.pvd`/`.vtu` files in ParaView on a desktop needs none of this.\n\n")
    with open(DOC, "w") as f:
        f.write(head + "\n".join(old[n] for n in names))


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("scenes", nargs="*", help="scene files (default: all shipped)")
    parser.add_argument("--vbe", default=VBE, help="the vbe binary (default build/vbe)")
    parser.add_argument("--keep", action="store_true",
                        help="keep the scratch directory with the runs")
    args = parser.parse_args(argv)
    shipped = sorted(glob.glob(os.path.join(ROOT, "parameters", "*.prm")),
                     key=lambda p: (gallery_name(p) != "default", p))  # default first
    shipped += sorted(glob.glob(os.path.join(ROOT, "parameters", "hard", "*.prm")))
    scenes = [os.path.abspath(s) for s in args.scenes] or shipped
    os.makedirs(PNG_DIR, exist_ok=True)
    scratch = tempfile.mkdtemp(prefix="vbe_gallery_")
    sections, start = {}, time.time()
    try:
        for scene in scenes:
            name, length = gallery_name(scene), length_unit(scene)
            out_dir = os.path.join(scratch, name)
            rc, seconds, message = run_scene(os.path.abspath(args.vbe), scene, out_dir)
            frame_time, files = last_frame(out_dir)
            status = "ok" if rc == 0 else f"FAILED (exit {rc}): {message}"
            print(f"{name:28s} {seconds:6.1f} s  {status}", flush=True)
            if not files:
                print(f"  no frame written, no picture for {name}")
                continue
            grid = read_grid(files)
            max_u = np.linalg.norm(ns.vtk_to_numpy(
                grid.GetPointData().GetArray("displacement")), axis=1).max()
            heading = name + (f"   t = {frame_time:g} s" if frame_time is not None else "")
            note = (f"run failed (exit {rc}): last written frame" if rc != 0 else
                    f"deformed (scale 1, max |u| = {max_u:.3g} {length}); grey: undeformed")
            found = obstacles(out_dir, frame_time)
            flat = grid.GetBounds()[5] - grid.GetBounds()[4] < 1e-12
            title = render(grid, os.path.join(PNG_DIR, name + ".png"), length,
                           heading, note, rc != 0, found)
            sections[name] = section(name, scene, rc, seconds, message, frame_time,
                                     title, max_u, length, found,
                                     last_contact(out_dir), flat,
                                     largest_pressure(out_dir))
    finally:
        if args.keep:
            print(f"runs kept in {scratch}")
        else:
            shutil.rmtree(scratch, ignore_errors=True)
    write_doc(sections, [gallery_name(s) for s in shipped])
    print(f"{len(sections)} pictures in doc/gallery/, doc/gallery.md; "
          f"{time.time() - start:.0f} s")


if __name__ == "__main__":
    ensure_renderer(sys.argv[1:])
    main(sys.argv[1:])
