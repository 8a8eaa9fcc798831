#!/usr/bin/python3
"""Contact measurements for doc/contact.md (issue 13).

    /usr/bin/python3 bench/contact/run.py                    # every part
    /usr/bin/python3 bench/contact/run.py --parts rest,tunnel
    /usr/bin/python3 bench/contact/run.py --doc-only         # from the json

Parts:
  rest    a block resting on the floor (2D and 3D, degree 1 and 2, d_hat
          default, /10, /100): contact force against the exact weight
          rho g V, the equilibrium gap against the barrier's prediction
  scenes  the three shipped contact scenes as shipped (Output/Interval=0):
          steps, iterations, retries, wall time, min distance, max force,
          the ball's bounces and energy history, the squeeze force against
          the closed form
  tunnel  parameters/contact_impact.prm at dt = 0.1, 0.2, 0.5 and 10, 30,
          100 m/s: min distance > 0 at every step?
  sphere  the impact disc dropped on a sphere centred under the middle of
          a face: the nodes stay out, do the faces? (doc/contact_sphere.png;
          reads the VTU frames with python3-vtk9)
  kinsol  the three scenes with Backend = kinsol (the ball drop cut to
          0.3 s): does it run, with how many retries and iterations

Every run is single-rank, one at a time. The numbers go to
doc/results/contact.json (a rerun of some parts keeps the others'); the
tables replace the part of doc/contact.md between the two 'measured'
markers. The vbe binary is $VBE or --vbe (default build/vbe); runs and the
generated block scenes go into a temporary folder (--work DIR keeps them).
"""
import argparse
import json
import math
import os
import shutil
import sys
import tempfile
import time

sys.dont_write_bytecode = True
HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))
import vbe_bench as vb  # noqa: E402
from vbe_bench import vt  # noqa: E402

ROOT = vb.ROOT
DOC = os.path.join(ROOT, "doc", "contact.md")
RESULTS = os.path.join(ROOT, "doc", "results", "contact.json")
COMMAND = "/usr/bin/python3 bench/contact/run.py"
BEGIN = "<!-- measured: begin (written by bench/contact/run.py) -->"
END = "<!-- measured: end -->"
PARTS = ("rest", "scenes", "tunnel", "sphere", "kinsol")
SCENES = {"ball_drop": "parameters/contact_ball_drop.prm",
          "squeeze": "parameters/contact_squeeze.prm",
          "impact": "parameters/contact_impact.prm"}
KINSOL = "Nonlinear solver/Backend=kinsol"
E, NU, RHO, G = 1e5, 0.3, 1000.0, 9.81  # the block, as the scenes
KEEP = ("step", "time", "dt", "newton_iterations", "retries", "gradient_norm",
        "elastic_energy", "kinetic_energy", "gravitational_energy", "barrier_energy",
        "total_energy", "min_distance", "contact_force", "feasibility_cuts",
        "converged", "wall_seconds")


# ---------------------------------------------------------------- running

def shown(text, work):
    """No machine paths in the results."""
    return text.replace(work + os.sep, "<work>/").replace(work, "<work>").replace(
        ROOT + os.sep, "")


def run(vbe, scene, sets, out, work, all_probes=False):
    """vbe run scene --set ... into out; a dict with the exit code, the last
    error line, the kept statistics rows, the last probe rows and the
    documented command (repository-relative, without the output folder)."""
    done = vt.run(vt.vbe_command(vbe, "run", scene, list(sets) +
                                 vt.output_sets(out, interval=None)), ROOT)
    text = done.stdout + done.stderr
    errors = vt.vbe_errors(text)
    rows = [{k: r[k] for k in KEEP if k in r}
            for r in vt.statistics(out, missing_ok=True)]
    every = vt.probes(out, missing_ok=True)
    probes = [p for p in every if p["step"] == every[-1]["step"]]
    scene_shown = os.path.relpath(scene, ROOT) if scene.startswith(ROOT) else \
        "<work>/" + os.path.basename(scene)
    return {"rc": done.returncode, "error": shown(errors[-1], work) if errors else "",
            "elapsed": done.seconds, "rows": rows, "probes": probes,
            "history": every if all_probes else [],
            "command": vt.shown_command("run", scene_shown, sets),
            "kinsol_messages": text.count("KINSOL ERROR")}


def summary(r):
    steps = r["rows"][1:]
    d = [s["min_distance"] for s in r["rows"]]
    return {"steps": len(steps),
            "newton": int(sum(s["newton_iterations"] for s in steps)),
            "retries": int(sum(s["retries"] for s in steps)),
            "cuts": int(sum(s["feasibility_cuts"] for s in steps)),
            "wall": steps[-1]["wall_seconds"] if steps else r["elapsed"],
            "min_distance": min(d) if d else None,
            "max_force": max(s["contact_force"] for s in steps) if steps else None,
            "end_time": r["rows"][-1]["time"] if r["rows"] else 0.0}


def energy_rises(rows):
    """Rises of total_energy from one step to the next: (count above
    1e-8 of the largest energy term, largest rise in J, its step, the scale)."""
    scale = vt.energy_scale(rows, vt.ENERGY_TERMS + ("barrier_energy",))
    rises = [(rows[n]["total_energy"] - rows[n - 1]["total_energy"], int(rows[n]["step"]))
             for n in range(1, len(rows))]
    big = [x for x in rises if x[0] > 1e-8 * scale]
    top = max(rises) if rises else (0.0, 0)
    return {"count": len(big), "largest": top[0], "step": top[1], "scale": scale}


def barrier(d, d_hat):
    """b(d) and b'(d) of the IPC log barrier."""
    if d >= d_hat:
        return 0.0, 0.0
    g, l = d - d_hat, math.log(d / d_hat)
    return -g * g * l, -2 * g * l - g * g / d


# ------------------------------------------------------------ the parts

BLOCK = """# A block resting on the floor (bench/contact/run.py)
set Dimension = {dim}
subsection Mesh
  set Source              = generator
  set Generator           = subdivided_hyper_rectangle
  set Generator arguments = {reps} : {p1} : {p2} : true
end
subsection Discretization
  set Finite element degree = {degree}
end
subsection Materials
  set Material ids = 0
  subsection Material 0
    set Model           = neo_hookean
    set Young's modulus = {E}
    set Poisson's ratio = {NU}
    set Density         = {RHO}
  end
end
subsection Boundary conditions
  set Clamped boundary ids =
end
subsection Loads
  set Gravity = {gravity}
end
subsection Contact
  set Obstacles        = plane: {normal} | 0
  set Barrier distance = {d_hat}
end
subsection Time
  set Time step = {dt}
  set End time  = {end}
end
subsection Nonlinear solver
  set Tolerance = 1e-9
end
subsection Linear solver
  set Solver = klu
end
subsection Output
  set Interval     = 0
  set Probe points = {probes}
end
"""
SIDE, LIFT, CELLS = 0.1, 5e-4, 4  # block edge, start gap, cells per edge
REST_DT, REST_END = 0.1, 3.0


def block_scene(dim, degree, d_hat, path):
    h, c = SIDE / CELLS, SIDE / 2
    if dim == 2:
        reps, p1, p2 = "%d, %d" % (CELLS, CELLS), "%g, %g" % (-c, LIFT), \
            "%g, %g" % (c, LIFT + SIDE)
        gravity, normal = "0, %g" % -G, "0, 1"
        # a vertex and the middle of a bottom edge (a Q2 node)
        probes = "0, %g; %g, %g" % (LIFT, h / 2, LIFT)
    else:
        reps = "%d, %d, %d" % (CELLS, CELLS, CELLS)
        p1, p2 = "%g, %g, %g" % (-c, -c, LIFT), "%g, %g, %g" % (c, c, LIFT + SIDE)
        gravity, normal = "0, 0, %g" % -G, "0, 0, 1"
        # a vertex, an edge middle, a face centre of the bottom
        probes = "0, 0, %g; %g, 0, %g; %g, %g, %g" % (LIFT, h / 2, LIFT, h / 2, h / 2, LIFT)
    vt.write_text(path, BLOCK.format(dim=dim, reps=reps, p1=p1, p2=p2, degree=degree,
                                     E=E, NU=NU, RHO=RHO, gravity=gravity,
                                     normal=normal, d_hat=d_hat, dt=REST_DT,
                                     end=REST_END, probes=probes))


def part_rest(vbe, work):
    out = []
    for dim in (2, 3):
        default = 1e-3 * SIDE * math.sqrt(dim)  # 1e-3 x the bounding-box diagonal
        for degree in (1, 2):
            for factor in (1, 10, 100):
                name = "block%dd_q%d_dhat%d" % (dim, degree, factor)
                scene = os.path.join(work, name + ".prm")
                d_hat = default / factor
                block_scene(dim, degree, d_hat, scene)
                r = run(vbe, scene, [], os.path.join(work, name), work)
                s = summary(r)
                weight = RHO * G * SIDE ** dim
                last = r["rows"][-1]
                kappa0 = E / (SIDE / CELLS)  # E / mean contact-face size
                pressure = RHO * G * SIDE  # rho g h under the block
                lift = [(p["uz"] if dim == 3 else p["uy"]) + LIFT for p in r["probes"]]
                # An interior bottom vertex of a degree-1 mesh carries about
                # rho g h times its weight, so kappa |b'(gap)| = rho g h there:
                # kappa at the end over kappa_0 is about 2^(adaptive doublings).
                ratio = pressure / (kappa0 * -barrier(lift[0], d_hat)[1]) \
                    if lift and lift[0] < d_hat else None
                res = {"dim": dim, "degree": degree, "factor": factor, "d_hat": d_hat,
                       "rc": r["rc"], "error": r["error"], "command": r["command"],
                       "weight": weight, "force": last["contact_force"],
                       "kinetic": last["kinetic_energy"], "gap": last["min_distance"],
                       "probe_gaps": lift, "kappa0": kappa0, "kappa_ratio": ratio}
                res.update(s)
                out.append(res)
                print("rest %-20s rc=%s F/W-1 = %.2e gap %.3g (d_hat %.3g) probes %s %.1f s"
                      % (name, r["rc"], res["force"] / weight - 1, res["gap"], d_hat,
                         ["%.3g" % x for x in lift], s["wall"]), flush=True)
    return out


def flights(rows):
    """The ball's flights after its first contact: (lift-off, landing, apex
    of the lowest node), from steps with no contact force."""
    touched, current, found = False, None, []
    for r in rows[1:]:
        if r["contact_force"] > 0:
            if current:
                found.append(current)
                current = None
            touched = True
        elif touched:
            if current is None:
                current = [r["time"], r["time"], r["min_distance"]]
            current[1] = r["time"]
            current[2] = max(current[2], r["min_distance"])
    if current:
        found.append(current + ["(still flying at the end)"])
    return found


def mass_of(vbe, scene, dim, work):
    """The body's mass (per unit thickness in 2D): 2 x the kinetic energy of
    a unit velocity, from row 0 of a one-step run."""
    one = ["0"] * dim
    one[0] = "1"
    r = run(vbe, scene, ["Initial conditions/Initial velocity=" + "; ".join(one),
                         "Time/End time=1e-3", "Time/Time step=1e-3", "Output/Interval=0"],
            os.path.join(work, "mass_" + os.path.basename(scene)), work)
    return 2 * r["rows"][0]["kinetic_energy"]


def squeeze_closed_form(l2, l1_measured):
    """Plane-strain neo_hookean bar at lambda_2 between frictionless plates,
    free sideways (P_11 = 0), quasi-static: lambda_1 and twice the plate
    force per unit thickness (what contact_force sums), 2 |P_22| x 0.4 m."""
    lam, mu = vt.lame(E, NU)
    lo, hi = 1.0, 3.0  # mu (l1^2 - 1) + lam ln(l1 l2) = 0 for l1
    for _ in range(200):
        l1 = (lo + hi) / 2
        if mu * (l1 * l1 - 1) + lam * math.log(l1 * l2) > 0:
            hi = l1
        else:
            lo = l1
    p22 = mu * l2 - mu / l2 + lam * math.log(l1 * l2) / l2
    return {"lambda_2": l2, "lambda_1": l1, "lambda_1_measured": l1_measured,
            "force": 2 * abs(p22) * 0.4}


def part_scenes(vbe, work):
    out = {}
    for key, scene in SCENES.items():
        path = os.path.join(ROOT, scene)
        sets = ["Output/Interval=0"]
        if key == "squeeze":  # + a vertex and an edge middle at the bottom and top
            sets.append("Output/Probe points=0, 0.05; 0.2, 0.05; 0, 0; 0.0125, 0; "
                        "0, 0.1; 0.0125, 0.1")
        r = run(vbe, path, sets, os.path.join(work, key), work, key == "ball_drop")
        res = {"rc": r["rc"], "error": r["error"], "command": r["command"]}
        res.update(summary(r))
        res["energy"] = energy_rises(r["rows"])
        res["end_force"] = r["rows"][-1]["contact_force"]
        res["end_kinetic"] = r["rows"][-1]["kinetic_energy"]
        res["end_distance"] = r["rows"][-1]["min_distance"]
        dim = 3 if key == "ball_drop" else 2
        if key != "squeeze":
            res["mass"] = mass_of(vbe, path, dim, work)
            res["weight"] = res["mass"] * G
        if key == "ball_drop":
            res["flights"] = flights(r["rows"])
            # the ball's bottom and top (the scene's probes) after 0.4 s
            late_p = [p for p in r["history"] if p["time"] > 0.4 + 1e-9]
            height = [a["uz"] - b["uz"] for b, a in zip(late_p[0::2], late_p[1::2])]
            res["squash"] = (max(height) - min(height)) / 2
            res["bottom_uz"] = [min(p["uz"] for p in late_p[0::2]),
                                max(p["uz"] for p in late_p[0::2])]
            res["lateral"] = max(max(abs(p["ux"]), abs(p["uy"])) for p in late_p)
            late = [x["contact_force"] for x in r["rows"] if x["time"] > 0.4 + 1e-9]
            res["mean_force_late"] = sum(late) / len(late)
            res["first_contact"] = next(x["time"] for x in r["rows"] if x["contact_force"] > 0)
            res["history"] = [{k: x[k] for k in ("time", "min_distance", "contact_force",
                                                 "total_energy", "newton_iterations")}
                              for x in r["rows"]]
        if key == "squeeze":
            # The Q2 faces are not flat at the 1e-4 m scale (vertex and edge
            # middle sit at different gaps); their mean height (Simpson on
            # an edge: (vertex + 2 middle) / 3) is the bar's height.
            pr = r["probes"]
            bottom = (pr[2]["uy"] + 2 * pr[3]["uy"]) / 3
            top = 0.1 + (pr[4]["uy"] + 2 * pr[5]["uy"]) / 3
            res["face_gaps"] = {"vertex": pr[2]["uy"] - 0.018, "middle": pr[3]["uy"] - 0.018}
            res["closed_form"] = squeeze_closed_form((top - bottom) / 0.1, 1 + pr[1]["ux"] / 0.2)
        out[key] = res
        print("scene %-10s rc=%s %d steps %d it %d retries %.1f s min d %.3g max F %.4g"
              % (key, r["rc"], res["steps"], res["newton"], res["retries"], res["wall"],
                 res["min_distance"], res["max_force"]), flush=True)
    return out


TUNNEL_DT = (0.1, 0.2, 0.5)
TUNNEL_V = (10, 30, 100)


def part_tunnel(vbe, work):
    out = []
    for dt in TUNNEL_DT:
        for v in TUNNEL_V:
            sets = ["Time/Time step=%g" % dt, "Initial conditions/Initial velocity=0; -%g" % v,
                    "Output/Interval=0"]
            r = run(vbe, os.path.join(ROOT, SCENES["impact"]), sets,
                    os.path.join(work, "tunnel_%g_%g" % (dt, v)), work)
            res = {"dt": dt, "v": v, "rc": r["rc"], "error": r["error"],
                   "command": r["command"],
                   "negative_steps": sum(1 for x in r["rows"] if x["min_distance"] <= 0)}
            res.update(summary(r))
            out.append(res)
            print("tunnel dt %g v %g rc=%s min d %.3g, %d it, %d retries, %d cuts"
                  % (dt, v, r["rc"], res["min_distance"], res["newton"], res["retries"],
                     res["cuts"]), flush=True)
    return out


SPHERE_R = 0.05  # under the middle of the disc's lowest face


def boundary_edges(vtu):
    """The deformed boundary edges of a degree-1 2D frame: (points, pairs)."""
    import vtk
    from vtk.util import numpy_support as ns
    reader = vtk.vtkXMLUnstructuredGridReader()
    reader.SetFileName(vtu)
    reader.Update()
    warp = vtk.vtkWarpVector()
    warp.SetInputData(reader.GetOutput())
    warp.SetInputArrayToProcess(0, 0, 0, 0, "displacement")
    surface = vtk.vtkGeometryFilter()
    surface.SetInputConnection(warp.GetOutputPort())
    clean = vtk.vtkCleanPolyData()  # deal.II writes every cell's own points
    clean.SetInputConnection(surface.GetOutputPort())
    edges = vtk.vtkFeatureEdges()
    for off in ("FeatureEdgesOff", "NonManifoldEdgesOff", "ManifoldEdgesOff"):
        getattr(edges, off)()
    edges.BoundaryEdgesOn()
    edges.SetInputConnection(clean.GetOutputPort())
    edges.Update()
    out = edges.GetOutput()
    points = ns.vtk_to_numpy(out.GetPoints().GetData())[:, :2]
    return points, ns.vtk_to_numpy(out.GetLines().GetConnectivityArray()).reshape(-1, 2)


def frames(out_dir):
    import xml.etree.ElementTree as ET
    return [os.path.join(out_dir, d.get("file")) for d in
            ET.parse(os.path.join(out_dir, "solution.pvd")).getroot().iter("DataSet")]


def edge_distances(vtu, centre, radius):
    """(min node distance, min distance over 41 points of every boundary
    edge) of one frame to the sphere (degree 1: straight edges)."""
    import numpy as np
    points, pairs = boundary_edges(vtu)
    c = np.array(centre)
    s = np.linspace(0, 1, 41)[:, None, None]
    samples = points[pairs[:, 0]][None] * (1 - s) + points[pairs[:, 1]][None] * s
    return (float((np.linalg.norm(points - c, axis=1) - radius).min()),
            float((np.linalg.norm(samples - c, axis=2) - radius).min()))


def plot_sphere(folder, centre, png, steps):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        import numpy as np
    except ImportError:
        return None
    files = frames(folder)
    fig, axes = plt.subplots(1, len(steps), figsize=(3.3 * len(steps), 3.6))
    t = np.linspace(0, 2 * np.pi, 200)
    for ax, step in zip(axes, steps):
        points, pairs = boundary_edges(files[step])
        for a, b in pairs:
            ax.plot(points[[a, b], 0], points[[a, b], 1], "k-", lw=1.0)
        ax.plot(points[:, 0], points[:, 1], "k.", ms=3)
        ax.plot(centre[0] + SPHERE_R * np.cos(t), centre[1] + SPHERE_R * np.sin(t), "r-")
        node, edge = edge_distances(files[step], centre, SPHERE_R)
        ax.set_title("step %d: nodes %.1e m out,\nfaces %.3f m in" % (step, node, -edge)
                     if edge < 0 else "step %d: clear" % step, fontsize=9)
        ax.set_aspect("equal")
        ax.tick_params(labelsize=7)
    fig.tight_layout()
    fig.savefig(png, dpi=80)
    plt.close(fig)
    return png


SPHERE_PNG = os.path.join(ROOT, "doc", "contact_sphere.png")


def part_sphere(vbe, work):
    """The impact disc (a 16-gon, degree 1) dropped at 10 m/s on a sphere
    (a circle) of radius 0.05 centred under the middle of its lowest face:
    the nodes never enter it, the straight faces between them may."""
    out = []
    # the disc's lowest faces span the angles 247.5..270 and 270..292.5 deg
    x_mid = 0.1 * math.cos(math.radians(258.75))
    for dt, guess in ((0.01, "predictor"), (0.1, "predictor"), (0.1, "previous")):
        obstacle = "sphere: %.6f, 0 | %g" % (x_mid, SPHERE_R)
        sets = ["Contact/Obstacles=" + obstacle, "Time/Time step=%g" % dt,
                "Time/End time=0.3", "Output/Interval=1"]
        if guess != "predictor":
            sets.append("Nonlinear solver/Initial guess=" + guess)
        folder = os.path.join(work, "sphere_%g_%s" % (dt, guess))
        r = run(vbe, os.path.join(ROOT, SCENES["impact"]), sets, folder, work)
        res = {"dt": dt, "guess": guess, "rc": r["rc"], "error": r["error"],
               "command": r["command"], "centre_x": x_mid,
               "first_step_newton": r["rows"][1]["newton_iterations"],
               "top_end_y": 0.3 + r["probes"][1]["uy"]}
        res.update(summary(r))
        try:
            per_frame = [edge_distances(f, (x_mid, 0.0), SPHERE_R) for f in frames(folder)]
            res["node_min"] = min(x[0] for x in per_frame)
            res["edge_min"] = min(x[1] for x in per_frame)
            res["engulfed_steps"] = [k for k, x in enumerate(per_frame) if x[1] < 0]
            if dt == 0.01 and guess == "predictor":
                res["png"] = plot_sphere(folder, (x_mid, 0.0), SPHERE_PNG, (1, 3, 4)) and \
                    "doc/contact_sphere.png"
        except ImportError:
            res["node_min"] = res["edge_min"] = None
        out.append(res)
        print("sphere dt %g %s rc=%s min d (statistics) %.3g, nodes %s, edges %s, top at %.3g" % (
            dt, guess, r["rc"], res["min_distance"], g3(res["node_min"]), g3(res["edge_min"]),
            res["top_end_y"]), flush=True)
    return out


KINSOL_SHORT = {"ball_drop": ["Time/End time=0.3"]}


def part_kinsol(vbe, work):
    out = {}
    for key, scene in SCENES.items():
        sets = [KINSOL, "Output/Interval=0", "Nonlinear solver/Iteration log=it.csv"] + \
            KINSOL_SHORT.get(key, [])
        r = run(vbe, os.path.join(ROOT, scene), sets, os.path.join(work, "kinsol_" + key),
                work)
        res = {"rc": r["rc"], "error": r["error"], "command": r["command"],
               "kinsol_messages": r["kinsol_messages"]}
        res.update(summary(r))
        # the refused evaluations: KINSOL's 'feasibility cuts'
        out[key] = res
        print("kinsol %-10s rc=%s %d steps to t = %g, %d it, %d retries, %d refused, %.1f s %s"
              % (key, r["rc"], res["steps"], res["end_time"], res["newton"], res["retries"],
                 res["cuts"], res["wall"], r["error"][:120]), flush=True)
    return out


# ------------------------------------------------------------- the doc

def g3(x, digits=3):
    return "-" if x is None else "%.*g" % (digits, x)


def doc_rest(rest):
    L = ["### A block resting on the floor", "",
         "A %g m block (%d cells per edge, neo_hookean, E = %.0e Pa, nu = %g, rho = %g "
         "kg/m^3, gravity %g m/s^2, contact on its whole surface) starts %g mm above the "
         "plane; dt = %g s for %g s (%d steps; at rest after about 10); the last step is "
         "shown. W = rho g V, the exact weight (N/m in 2D); F: contact_force; gap: "
         "min_distance. Probe gaps: the bottom's centre vertex / the middle of a bottom "
         "edge next to it (a node for degree 2) [/ the centre of a bottom face in 3D]. "
         "kappa_end / kappa_0 = rho g h / (kappa_0 |b'(gap at the centre vertex)|), degree "
         "1 only (the centre vertex carries rho g h times its weight): about 2^k after k "
         "adaptive doublings; kappa_0 = E / cell size = %.3g Pa/m." % (
             SIDE, CELLS, E, NU, RHO, G, 1e3 * LIFT, REST_DT, REST_END,
             round(REST_END / REST_DT), E / (SIDE / CELLS)), "",
         "| dim | degree | d_hat [m] | F / W - 1 | gap [m] | gap / d_hat | probe gaps [m] | "
         "kappa_end / kappa_0 | Newton it. | wall s |",
         "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rest:
        if r["rc"] != 0:
            L.append("| %d | %d | %.3g | **exit %s**: `%s` | | | | | | |" % (
                r["dim"], r["degree"], r["d_hat"], r["rc"], r["error"]))
            continue
        L.append("| %d | %d | %.3g | %.1e | %.3g | %.2f | %s | %s | %d | %.1f |" % (
            r["dim"], r["degree"], r["d_hat"], r["force"] / r["weight"] - 1, r["gap"],
            r["gap"] / r["d_hat"], " / ".join("%.3g" % x for x in r["probe_gaps"]),
            g3(r["kappa_ratio"]) if r["degree"] == 1 else "-", r["newton"], r["wall"]))
    ok = [r for r in rest if r["rc"] == 0]
    if ok:
        worst = max(abs(r["force"] / r["weight"] - 1) for r in ok)
        L += ["", "At rest the barrier carries exactly the weight: |F / W - 1| <= %.1e in "
              "every run. The gap is the barrier's error in position and falls with d_hat "
              "(gap / d_hat from %.2f to %.2f); with the smaller d_hat it fell below "
              "d_hat / 10 on the way down and kappa doubled (kappa_end / kappa_0 near 2 "
              "and 16), and Newton needs more iterations (%s). With degree 2 the gap of a "
              "bottom vertex is %.2f to %.2f times the smallest probe gap (an edge middle "
              "or face centre; the weights are the shape functions' integrals, above)." % (
                  worst, max(r["gap"] / r["d_hat"] for r in ok),
                  min(r["gap"] / r["d_hat"] for r in ok),
                  ", ".join("%d" % r["newton"] for r in ok if r["dim"] == 2 and
                            r["degree"] == 1) + " for 2D degree 1",
                  min(r["probe_gaps"][0] / min(r["probe_gaps"]) for r in ok
                      if r["degree"] == 2),
                  max(r["probe_gaps"][0] / min(r["probe_gaps"]) for r in ok
                      if r["degree"] == 2))]
    L += ["", "Command (2D, degree 1, default d_hat): `%s`, the block scene written by "
          "the script (`BLOCK`, `block_scene()`; `Barrier distance` = d_hat, `Finite "
          "element degree`, `Dimension` as in the table)." % rest[0]["command"], ""]
    return L


def rise_text(e):
    if e["largest"] <= 0:
        return ("The total energy never rose from one step to the next (the smallest "
                "decrease: %.3g J; largest energy term %.3g J)." % (-e["largest"], e["scale"]))
    return ("The total energy rose %d times by more than 1e-8 of the largest energy term "
            "(%.3g J); the largest rise, %.3g J (%.2g of it), at step %d." % (
                e["count"], e["scale"], e["largest"], e["largest"] / e["scale"], e["step"]))


def doc_scenes(sc):
    L = ["### The shipped scenes", "",
         "As shipped, without VTU output (`--set Output/Interval=0`); min distance over "
         "every step; energy rises: steps where total_energy (barrier included) rose by "
         "more than 1e-8 of the largest energy term, and the largest rise relative to "
         "that term.", "",
         "| scene | exit | steps | Newton it. | retries | CCD cuts | wall s | min distance [m] | "
         "max contact force | force at the end / weight | energy rises | largest rise / scale |",
         "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    unit = {"ball_drop": "N", "squeeze": "N/m", "impact": "N/m"}
    for key, r in sc.items():
        L.append("| %s | %s | %d | %d | %d | %d | %.1f | %.3g | %.4g %s | %s | %d | %s |" % (
            SCENES[key], r["rc"], r["steps"], r["newton"], r["retries"], r["cuts"], r["wall"],
            r["min_distance"], r["max_force"], unit[key],
            "%.4f" % (r["end_force"] / r["weight"]) if "weight" in r else "-",
            r["energy"]["count"], "%.2g" % (r["energy"]["largest"] / r["energy"]["scale"])
            if r["energy"]["largest"] > 0 else "-"))
    L.append("")
    q = sc.get("squeeze")
    if q and q["energy"]["count"]:
        L.append("The squeeze's energy rises are the work of the closing plates on the bar "
                 "(moving obstacles put energy in; its elastic energy reaches %.3g J)." %
                 q["energy"]["scale"])
        L.append("")
    b = sc.get("ball_drop")
    if b:
        L.append("Ball drop: mass %.4g kg (the mesh's volume, from the kinetic energy of a "
                 "unit velocity), weight %.4g N; first contact at t = %.3g s. Flights after "
                 "it (no contact force), with the highest gap of the lowest node:" % (
                     b["mass"], b["weight"], b["first_contact"]))
        L.append("")
        L.append("| lift-off t [s] | landing t [s] | apex gap [mm] |")
        L.append("|---|---|---|")
        for f in b["flights"]:
            L.append("| %.3f | %.3f | %.2f |" % (f[0], f[1], 1e3 * f[2]))
        L.append("")
        L.append("After the second landing the ball stays on the floor (after t = 0.4 s its "
                 "bottom probe moves by %.2g mm, sideways by at most %.2g mm) and vibrates "
                 "in its squash mode: the top moves by +-%.1f mm relative to the bottom, "
                 "and the contact force swings around the weight (%.4g N at t = 1 s, %.4f "
                 "W; its mean over 0.4 < t <= 1 s is %.4f W). %s" % (
                     1e3 * (b["bottom_uz"][1] - b["bottom_uz"][0]), 1e3 * b["lateral"],
                     1e3 * b["squash"], b["end_force"], b["end_force"] / b["weight"],
                     b["mean_force_late"] / b["weight"], rise_text(b["energy"])))
        L.append("")
    s = sc.get("squeeze")
    if s:
        cf = s["closed_form"]
        L.append("Squeeze: at t = 2 s the plates are 64 mm apart. The degree-2 faces on "
                 "them are not flat at this scale: a vertex sits %.3g m and an edge middle "
                 "%.3g m from its plate (the node weights, see the block), so the bar's "
                 "height is taken as the faces' mean position ((vertex + 2 middle) / 3 on "
                 "an edge): lambda_2 = %.5f. The plane-strain neo_hookean closed form for "
                 "a bar between frictionless plates, free sideways (P_11 = 0), gives "
                 "lambda_1 = %.5f (measured at the end of the bar: %.5f) and twice the "
                 "plate force 2 |P_22| x 0.4 m = %.5g N/m; contact_force is %.5g N/m "
                 "(%+.1e relative)." % (
                     s["face_gaps"]["vertex"], s["face_gaps"]["middle"], cf["lambda_2"],
                     cf["lambda_1"], cf["lambda_1_measured"], cf["force"], s["end_force"],
                     s["end_force"] / cf["force"] - 1))
        L.append("")
    L.append("Commands: " + "; ".join("`%s`" % r["command"] for r in sc.values()) + ".")
    L.append("")
    return L


def doc_tunnel(tu):
    L = ["### No tunnelling", "",
         "`%s` with the time step and the initial speed changed (the disc starts "
         "0.1 m above the floor, so at 100 m/s and dt = 0.5 s the unconstrained step "
         "would carry it 50 m through it):" % SCENES["impact"], "",
         "| dt [s] | speed [m/s] | exit | steps | Newton it. | retries | CCD cuts | "
         "min distance [m] | steps with distance <= 0 |",
         "|---|---|---|---|---|---|---|---|---|"]
    for r in tu:
        L.append("| %g | %g | %s | %d | %d | %d | %d | %.3g | %d |" % (
            r["dt"], r["v"], r["rc"] if r["rc"] == 0 else "**%s**" % r["rc"], r["steps"],
            r["newton"], r["retries"], r["cuts"], r["min_distance"], r["negative_steps"]))
    bad = [r for r in tu if r["rc"] != 0 or r["negative_steps"]]
    L += ["", "%s; the smallest distance of all is %.2g m. The faster the disc, the more "
          "line-search steps are cut at the time of impact." % (
              "Every run ends normally with no step at distance <= 0" if not bad else
              "%d runs fail or penetrate" % len(bad), min(r["min_distance"] for r in tu))]
    L += ["", "Command, e.g.: `%s`." % tu[-1]["command"], ""]
    return L


def doc_sphere(sp):
    L = ["### A sphere between two nodes", "",
         "`%s` with the floor replaced by a sphere (a circle in 2D) of radius %g m centred "
         "at (%.4f, 0), under the middle of the disc's lowest face (the disc's boundary "
         "is a 16-gon of faces 39 mm long), 0.3 s. Node distance: min_distance over every "
         "step; face distance: the smallest distance to the sphere of 41 points on every "
         "boundary face, over every written frame (negative: inside the sphere). Passed "
         "through: the top of the disc ends below the sphere." % (
             SCENES["impact"], SPHERE_R, sp[0]["centre_x"]), "",
         "| dt [s] | initial guess | exit | steps | Newton it. (step 1) | node distance [m] | "
         "face distance [m] | steps with a face inside | top of the disc at the end, y [m] "
         "| passed through |",
         "|---|---|---|---|---|---|---|---|---|---|"]
    for r in sp:
        L.append("| %g | %s | %s | %d | %d (%d) | %.3g | %s | %s | %.3g | %s |" % (
            r["dt"], r["guess"], r["rc"], r["steps"], r["newton"], r["first_step_newton"],
            r["min_distance"], g3(r["edge_min"]),
            ", ".join(str(k) for k in r.get("engulfed_steps", [])) or "none",
            r["top_end_y"], "yes" if r["top_end_y"] < -SPHERE_R else "no"))
    L.append("")
    inside = [r for r in sp if r["edge_min"] is not None and r["edge_min"] < 0]
    through = [r for r in sp if r["top_end_y"] < -SPHERE_R]
    pred = [r for r in sp if r["dt"] == 0.1 and r["guess"] == "predictor"]
    prev = [r for r in sp if r["dt"] == 0.1 and r["guess"] == "previous"]
    accepted = pred[0]["first_step_newton"] <= 1
    L.append(("The nodes are outside the sphere at the end of every step, but %s%s. At "
              "dt = 0.1 s " + ("the predictor carries the disc past the sphere in one "
              "step and is accepted as the initial guess (%d Newton iteration%s in step "
              "1): there even the nodes cross the sphere." if accepted else "the "
              "predictor, which would carry the disc past the sphere, is refused as the "
              "initial guess (a node touches the sphere on the way to it), and step 1 "
              "starts from x_n (%d Newton iteration%s).") + " Starting "
              "from x_n (`Initial guess = previous`) step 1 takes %d iterations and ends "
              "%s.") % (
                 "at dt = %g s the sphere gets %.3f m deep into the disc between two nodes "
                 "(the face between them stretched across it, pictures)" % (
                     inside[0]["dt"], -inside[0]["edge_min"]) if inside else
                 "no face came inside it",
                 ", and in %s of %d runs the disc ends below the sphere: it passed "
                 "through" % (len(through), len(sp)) if through else "",
                 pred[0]["first_step_newton"], "" if pred[0]["first_step_newton"] == 1 else "s",
                 prev[0]["first_step_newton"],
                 "below the sphere as well, the nodes having gone around it" if
                 prev[0]["top_end_y"] < -SPHERE_R else "above the sphere"))
    L.append("")
    png = [r["png"] for r in sp if r.get("png")]
    if png:
        L += ["![the disc and the sphere](contact_sphere.png)", "",
              "dt = 0.01 s, steps 1, 3 and 4 (black: the disc's boundary nodes and faces; "
              "red: the sphere).", ""]
    L += ["Commands: " + "; ".join("`%s`" % r["command"] for r in sp) + ".", ""]
    return L


def doc_kinsol(ki, sc):
    L = ["### KINSOL", "",
         "The same scenes with `--set \"%s\"` (KINSOL's default strategy, linesearch; the "
         "ball drop to t = 0.3 s). Newton's counts for the same span for comparison "
         "(from the runs above). Refused: evaluations at penetrating states returned to "
         "KINSOL as recoverable errors." % KINSOL, "",
         "| scene | exit | reached t [s] | steps | KINSOL it. | retries | refused | wall s | "
         "min distance [m] | Newton: steps, it., retries |",
         "|---|---|---|---|---|---|---|---|---|---|"]
    for key, r in ki.items():
        ref = "-"
        if sc and key in sc:
            if key == "ball_drop" and "history" in sc[key]:
                h = [x for x in sc[key]["history"][1:] if x["time"] <= 0.3 + 1e-12]
                ref = "%d, %d, 0" % (len(h), sum(x["newton_iterations"] for x in h))
            else:
                ref = "%d, %d, %d" % (sc[key]["steps"], sc[key]["newton"], sc[key]["retries"])
        L.append("| %s | %s | %.3g | %d | %d | %d | %d | %.1f | %s | %s |" % (
            SCENES[key], r["rc"], r["end_time"], r["steps"], r["newton"], r["retries"],
            r["cuts"], r["wall"], g3(r["min_distance"]), ref))
        if r["error"]:
            L.append("")
            L.append("%s: `%s`" % (SCENES[key], r["error"][:400]))
            L.append("")
    L += ["", "Commands: " + "; ".join("`%s`" % r["command"] for r in ki.values()) + ".", ""]
    return L


def write_doc(results):
    done = results["parts"]
    L = [BEGIN, "",
         "Made by `%s` (one part: `--parts rest`, `scenes`, `tunnel`, `sphere` or "
         "`kinsol`) on %s, "
         "one run at a time, single rank; part times: %s. The numbers are in "
         "`doc/results/contact.json`." % (
             COMMAND, results["machine"],
             ", ".join("%s %.0f s" % (p, results["seconds"][p]) for p in PARTS if p in done)),
         ""]
    if "rest" in done:
        L += doc_rest(done["rest"])
    if "scenes" in done:
        L += doc_scenes(done["scenes"])
    if "tunnel" in done:
        L += doc_tunnel(done["tunnel"])
    if "sphere" in done:
        L += doc_sphere(done["sphere"])
    if "kinsol" in done:
        L += doc_kinsol(done["kinsol"], done.get("scenes"))
    L.append(END)
    block = "\n".join(L)
    text = open(DOC).read() if os.path.exists(DOC) else "# Contact\n\n%s\n%s\n" % (BEGIN, END)
    if BEGIN not in text or END not in text:
        sys.exit("doc/contact.md has no measured markers")
    head, rest = text.split(BEGIN, 1)
    tail = rest.split(END, 1)[1]
    with open(DOC, "w") as f:
        f.write(head + block + tail)
    print("wrote doc/contact.md")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--parts", default=",".join(PARTS))
    parser.add_argument("--vbe", default=vb.VBE)
    parser.add_argument("--work", help="keep the runs in this folder")
    parser.add_argument("--doc-only", action="store_true")
    args = parser.parse_args()
    results = {"parts": {}, "seconds": {}}
    if os.path.exists(RESULTS):
        with open(RESULTS) as f:
            results = json.load(f)
    if not args.doc_only:
        vbe = os.path.abspath(args.vbe)
        if not os.access(vbe, os.X_OK):
            sys.exit("no vbe binary at %s (--vbe or VBE)" % vbe)
        work = os.path.abspath(args.work) if args.work else tempfile.mkdtemp(
            prefix="vbe_contact_")
        os.makedirs(work, exist_ok=True)
        functions = {"rest": part_rest, "scenes": part_scenes, "tunnel": part_tunnel,
                     "sphere": part_sphere, "kinsol": part_kinsol}
        try:
            for part in args.parts.split(","):
                start = time.time()
                results["parts"][part] = functions[part](vbe, work)
                results["seconds"][part] = time.time() - start
        finally:
            if not args.work:
                shutil.rmtree(work, ignore_errors=True)
        results["machine"] = vb.machine_note()
        os.makedirs(os.path.dirname(RESULTS), exist_ok=True)
        with open(RESULTS, "w") as f:
            json.dump(results, f, indent=1)
    write_doc(results)


if __name__ == "__main__":
    main()
