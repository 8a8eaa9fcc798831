#!/usr/bin/python3
"""Cook's membrane validation: the vertical displacement of the tapered
panel computed by vbe for Q1, Q2 (quadrilaterals/hexahedra) and P1, P2
(triangles/tetrahedra) on N x N meshes, against published and independent
reference values. Three problems:

- hyperelastic: parameters/cooks_membrane.prm (_tri.prm for triangles), the
  code gallery's compressible decoupled Neo-Hookean in plane strain,
  u_y at the top corner (48, 60), probe 0;
- linear: the same scenes with Model = linear, E = 0.9375, nu = 0.25 in
  plane strain (equivalent to the classic plane-stress E = 1, nu = 1/3) and
  one load step, u_y at the middle of the loaded edge (48, 52), probe 1;
- slab: the code gallery's own setting, a 1 mm thick 3D slab with
  traction-free faces z = +-0.5, parameters/cooks_membrane_slab.prm
  (hexahedra, one through the thickness) and _slab_tet.prm (tetrahedra,
  mirror-symmetric about z = 0), u_y at (48, 60, 0.5), probe 0, next to
  the gallery's published table. Plus a stability check: the slab's
  in-plane equilibrium, the one the table reports, is unstable, and a small
  out-of-plane traction makes vbe find a deflected state of lower energy.

Writes doc/validation.md and doc/validation.png.

    /usr/bin/python3 bench/validation/cooks_membrane.py      (after scripts/build)
    /usr/bin/python3 bench/validation/cooks_membrane.py --sizes 2,4 --doc /tmp/x \
        --vbe /tmp/vbe_copy

The same-mesh FEniCSx values below are made by
bench/validation/fenicsx_cooks.py.

The reference values and where they come from:
bench/validation/cooks_references.md.
"""
import argparse
import math
import os
import resource
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
import vbe_bench  # noqa: E402
from vbe_bench import ROOT, machine_note, run, totals, vt  # noqa: E402

SIZES = (2, 4, 8, 16, 32)

# label -> (scene, mesh file pattern, degree)
ELEMENTS = {
    "Q1": ("cooks_membrane.prm", "cooks_membrane_{n}.msh", 1),
    "Q2": ("cooks_membrane.prm", "cooks_membrane_{n}.msh", 2),
    "P1": ("cooks_membrane_tri.prm", "cooks_membrane_tri_{n}.msh", 1),
    "P2": ("cooks_membrane_tri.prm", "cooks_membrane_tri_{n}.msh", 2),
}
SLAB_ELEMENTS = {
    "Q1": ("cooks_membrane_slab.prm", "cooks_membrane_slab_{n}.msh", 1),
    "Q2": ("cooks_membrane_slab.prm", "cooks_membrane_slab_{n}.msh", 2),
    "P1": ("cooks_membrane_slab_tet.prm", "cooks_membrane_slab_tet_{n}.msh", 1),
    "P2": ("cooks_membrane_slab_tet.prm", "cooks_membrane_slab_tet_{n}.msh", 2),
}

REFERENCES_NOTE = "bench/validation/cooks_references.md"

# Independent values on the same meshes: bench/validation/fenicsx_cooks.py
# (FEniCSx/dolfinx 0.5.2, the same energy written in UFL, the committed
# .msh files read as they are, so the same nodes, diagonals and cells;
# p+1 Gauss points per direction on quadrilaterals/hexahedra and a rule of
# degree 2p+1 on triangles/tetrahedra as vbe's QGaussSimplex(p+1), 10 load
# steps, Newton with LU to 1e-12; 10 decimals). Plane strain, u_y(48, 60):
#   fenicsx_cooks.py --json
SAME_MESH_HYPERELASTIC = {
    "Q1": {2: 8.3968633640, 4: 11.5383834854, 8: 13.0693711550, 16: 13.5769590168, 32: 13.7213627053},
    "Q2": {2: 13.3480932149, 4: 13.6811624065, 8: 13.7505152230, 16: 13.7670828156, 32: 13.7713066285},
    "P1": {2: 8.9360799516, 4: 11.7778908233, 8: 13.1236777104, 16: 13.5885650633, 32: 13.7248423977},
    "P2": {2: 13.4389113213, 4: 13.6946921638, 8: 13.7545780030, 16: 13.7685906201, 32: 13.7718222772},
}
# Linear, plane strain E = 0.9375, nu = 0.25, u_y(48, 52):
#   fenicsx_cooks.py --json --law linear --steps 1 --E 0.9375 --nu 0.25
SAME_MESH_LINEAR = {
    "Q1": {2: 11.8451795035, 4: 18.2991658325, 8: 22.0791833895, 16: 23.4304112601, 32: 23.8176339557},
    "Q2": {2: 23.2886611015, 4: 23.8397494290, 8: 23.9253944286, 16: 23.9494098558, 32: 23.9607745867},
    "P1": {2: 11.9928026166, 4: 18.2836804451, 8: 22.0224181449, 16: 23.4120002029, 32: 23.8154935586},
    "P2": {2: 23.3016021155, 4: 23.8568059672, 8: 23.9355963400, 16: 23.9515522908, 32: 23.9614543415},
}
# The 3D slab, u_y(48, 60, 0.5): fenicsx_cooks.py --json --case slab
SAME_MESH_SLAB = {
    "Q1": {2: 8.7237295595, 4: 12.0244862899, 8: 13.6081038041, 16: 14.1289610111, 32: 14.2778061540},
    "Q2": {2: 13.8312952711, 4: 14.2160694058, 8: 14.3005905000, 16: 14.3227027722, 32: 14.3297660402},
    "P1": {2: 9.0213997677, 4: 12.0729786691, 8: 13.5825556207, 16: 14.1129750493, 32: 14.2708559926},
    "P2": {2: 13.9018849101, 4: 14.2156446679, 8: 14.2975849905, 16: 14.3205916167, 32: 14.3283632203},
}
# The published table of the deal.II code gallery (README.md, "Tip
# y-displacement (in mm)"): a 1 mm thick 3D slab whose faces z = +-0.5 are
# traction free, so not plane strain (cooks_references.md, section 1).
GALLERY = {
    "Q1": {2: 8.72, 4: 12.02, 8: 13.61, 16: 14.13, 32: 14.28},
    "Q2": {2: 13.83, 4: 14.22, 8: 14.30, 16: 14.32, 32: 14.33},
}
GALLERY_CITATION = ("J-P. V. Pelteret and A. McBride, *The deal.II code gallery: "
                    "Quasi-Static Finite-Strain Compressible Elasticity*, 2016, "
                    "DOI 10.5281/zenodo.1228964 (`dealii/code-gallery`, "
                    "`Quasi_static_Finite_strain_Compressible_Elasticity/README.md`, "
                    "\"Tip y-displacement (in mm)\")")

# The stability check: hexahedral slab, N = 8, with a small out-of-plane
# traction added on x = 48 (1.6e-3 of the shear traction).
STABILITY_N = 8
STABILITY_TRACTION = "0; 0.0625*t; 1e-4*t"
SLAB_SADDLE = ["Nonlinear solver/Minimum certificate/Check=final",
               "Nonlinear solver/Minimum certificate/Escape budget=0"]
# The lowest eigenvalues of the Hessian (clamped dofs removed) at the
# in-plane equilibrium at t = 1, N = 8, from
# bench/validation/fenicsx_cooks.py --case slab --sizes 8 --stability.
SLAB_EIGENVALUES = {
    "Q1": [-5.6005e-03, -3.7076e-03, -2.3564e-04, 3.3777e-04],
    "Q2": [-3.0112e-02, -1.7040e-02, -1.0427e-02, -7.3811e-03],
    "P1": [-9.2682e-05, 1.9347e-04, 8.4931e-04, 2.7390e-03],
    "P2": [-1.3938e-02, -7.9493e-03, -3.8163e-03, -2.4882e-03],
}

STUDIES = [
    {
        "key": "hyperelastic",
        "elements": ELEMENTS,
        "dim": 2,
        "title": "Hyperelastic: compressible decoupled Neo-Hookean, plane strain",
        "overrides": [],
        "probe": 0,
        "point": "(48, 60)",
        "same_mesh": SAME_MESH_HYPERELASTIC,
        "converged": 13.772,
        "converged_label": "13.772 mm, plane strain, converged (FEniCSx Q2 and P2 "
                           "at N = 64)",
        # Richardson extrapolation of FEniCSx Q2 and P2 at N = 16, 32, 64
        # (cooks_references.md, section 4): the error axis of the plot.
        "extrapolated": 13.7726,
        "published": GALLERY,
        "published_is_reference": False,
        "published_label": "the deal.II code gallery's published table "
                           "(README.md). It is a 1 mm thick 3D slab whose faces "
                           "z = +-0.5 are traction free (cook_membrane.cc selects "
                           "them by x instead of z), so it is not plane strain "
                           "and lies 3-4 % above; vbe reproduces it in that "
                           "setting in the section \"3D slab\" below "
                           "(references note, section 1)",
    },
    {
        "key": "linear",
        "elements": ELEMENTS,
        "dim": 2,
        "title": "Linear elastic: classic plane-stress Cook's membrane "
                 "(E = 1, nu = 1/3, F = 1), run as plane strain E = 0.9375, "
                 "nu = 0.25",
        "overrides": ["Materials/Material 1/Model=linear",
                      "Materials/Material 1/Young's modulus=0.9375",
                      "Materials/Material 1/Poisson's ratio=0.25",
                      "Time/Time step=1"],
        "probe": 1,
        "point": "(48, 52)",
        "same_mesh": SAME_MESH_LINEAR,
        "converged": 23.96,
        "converged_label": "23.96, the classic converged value (ENERCALC C-04, "
                           "Bergan & Felippa 1985; FinEtools convutip 23.97)",
        "extrapolated": 23.9675,
        "published": None,
        "published_label": None,
    },
    {
        "key": "slab",
        "elements": SLAB_ELEMENTS,
        "dim": 3,
        "title": "3D slab (the code gallery's setting)",
        # The gallery's values are those of the flat, mirror-symmetric
        # branch, a saddle at the full load: certified (flagged) but not
        # left, so that the table reproduces them (doc/stability.md).
        "overrides": SLAB_SADDLE,
        "probe": 0,
        "point": "(48, 60, 0.5)",
        "same_mesh": SAME_MESH_SLAB,
        "converged": 14.33,
        "converged_label": "14.33 mm, the gallery's Q2 at N = 32 and 64 "
                           "(FEniCSx Q2 on this slab at N = 64: SLAB_Q2_64)",
        "extrapolated": None,  # set in main() from SAME_MESH_SLAB
        "published": GALLERY,
        "published_is_reference": True,
        "published_label": "the gallery's published table, " + GALLERY_CITATION
                           + ". It prints 2 decimals, so a value that rounds to "
                           "it agrees to its precision (|difference| <= 0.005 mm)",
    },
]
# FEniCSx Q2 on the slab at N = 64 (meshes/cooks_membrane_slab.geo with
# N = 64, not committed; fenicsx_cooks.py --case slab --element Q2 --sizes 64
# --meshes DIR, 150k dofs, 4.5 min).
SLAB_Q2_64 = 14.33189483


def richardson(values, sizes):
    """Extrapolates the last three values of values[n] (n doubling) with the
    observed order; returns (limit, order)."""
    a, b, c = (values[n] for n in sizes[-3:])
    ratio = (b - a) / (c - b)
    return c + (c - b) / (ratio - 1), math.log2(ratio)


def dofs(study, element, n):
    """Total displacement dofs (clamped ones included) of the N x N mesh:
    (pN + 1)^2 nodes per layer of nodes, for Q_p on quadrilaterals and for
    P_p on the two triangles per quadrilateral alike; in the slab p + 1
    layers for hexahedra (one element thick) and 2p + 1 for tetrahedra (two
    thick)."""
    p = study["elements"][element][2]
    if study["dim"] == 2:
        return 2 * (p * n + 1) ** 2
    layers = p + 1 if element.startswith("Q") else 2 * p + 1
    return 3 * (p * n + 1) ** 2 * layers


def final_probe(path, probe):
    """(time, ux, uy, uz) of the last row of probes.csv for the probe index
    (uz = 0 in 2D)."""
    rows = vt.probe_rows(vt.read_rows(path), probe)
    if not rows:
        raise ValueError(f"{path}: no rows for probe {probe}")
    last = rows[-1]
    return (float(last["time"]), float(last["ux"]), float(last["uy"]),
            float(last.get("uz") or 0.0))


def run_one(scene, mesh, degree, overrides, out, probe):
    """One vbe run; the probe at the final time and the run's totals."""
    overrides = [
        "Mesh/File=" + os.path.join(ROOT, "meshes", mesh),
        f"Discretization/Finite element degree={degree}",
    ] + overrides
    start = time.monotonic()
    rows, _, rc = run(os.path.join(ROOT, "parameters", scene), overrides, out)
    wall = time.monotonic() - start  # the whole process, start-up included
    LOAD.append(os.getloadavg()[0])
    t, ux, uy, uz = final_probe(os.path.join(out, "probes.csv"), probe)
    ok = rc == 0 and abs(t - 1.0) < 1e-9
    sums = totals(rows)
    return {"uy": uy if ok else None, "ux": ux, "uz": uz, "rc": rc, "time": t,
            "newton": sums["newton"], "retries": sums["retries"],
            "wall": wall, "potential": float(rows[-1]["total_energy"]),
            "negative": int(rows[-1].get("negative_eigenvalues", -1))}


LOAD = []  # the 1-minute load average after each run


def same_mesh_cell(value, same):
    """vbe's probes.csv has 12 significant digits: equal there is '0'."""
    d = rel(value, same)
    return "0 (12 digits)" if d == 0 else f"{d:+.1e}"


def run_study(study, sizes, tmp):
    results = {}
    for element, (scene, mesh, degree) in study["elements"].items():
        for n in sizes:
            out = os.path.join(tmp, study["key"], f"{element}_{n}")
            r = run_one(scene, mesh.format(n=n), degree, study["overrides"],
                        out, study["probe"])
            results[(element, n)] = r
            print(f"{study['key']:12s} {element} N={n:2d}: "
                  + (f"u_y = {r['uy']:.6f} ({r['wall']:.1f} s)" if r["uy"] is not None
                     else f"failed (rc {r['rc']}, t = {r['time']})"),
                  flush=True)
    return results


def run_stability(tmp, slab_results):
    """Q1 and Q2 on the hexahedral slab at N = STABILITY_N with and without
    the small out-of-plane traction."""
    rows = {}
    for element in ("Q1", "Q2"):
        scene, mesh, degree = SLAB_ELEMENTS[element]
        out = os.path.join(tmp, "stability", element)
        perturbed = run_one(scene, mesh.format(n=STABILITY_N), degree,
                            [f"Loads/Traction/Traction={STABILITY_TRACTION}"],
                            out, 0)
        rows[element] = (slab_results.get((element, STABILITY_N)), perturbed)
        print(f"stability    {element} N={STABILITY_N}: perturbed u = "
              f"({perturbed['ux']:.4f}, {perturbed['uy']}, {perturbed['uz']:.4f})",
              flush=True)
    return rows


def rel(a, b):
    return (a - b) / b


def table(study, results, sizes):
    head = ["element", "N", "dofs", "Newton its", "wall s",
            f"vbe u_y{study['point']}",
            "FEniCSx, same mesh", "vbe vs same mesh",
            f"vs converged {study['converged']}"]
    compare = study["published"] and study["published_is_reference"]
    if study["published"]:
        head += ["code gallery" if compare else "code gallery (3D slab)"]
    if compare:
        head += ["vbe vs gallery", "same to 2 decimals"]
    certified = study["overrides"] is SLAB_SADDLE
    if certified:
        head += ["negative eigenvalues at t = 1"]
    lines = ["| " + " | ".join(head) + " |",
             "|" + "---|" * len(head)]
    for element in study["elements"]:
        for n in sizes:
            r = results[(element, n)]
            same = study["same_mesh"][element].get(n)
            cells = [element, str(n), str(dofs(study, element, n)),
                     str(r["newton"]), f"{r['wall']:.1f}"]
            if r["uy"] is None:
                cells += [f"failed (exit {r['rc']}, t = {r['time']:g})", "", "", ""]
            else:
                cells += [f"{r['uy']:.6f}",
                          "" if same is None else f"{same:.6f}",
                          "" if same is None else same_mesh_cell(r["uy"], same),
                          f"{100 * rel(r['uy'], study['converged']):+.3f} %"]
            if study["published"]:
                pub = study["published"].get(element, {}).get(n)
                cells.append("" if pub is None else f"{pub:.2f}")
                if compare:
                    if pub is None or r["uy"] is None:
                        cells += ["", ""]
                    else:
                        cells += [f"{100 * rel(r['uy'], pub):+.3f} %",
                                  "yes" if abs(r["uy"] - pub) <= 0.005 + 1e-12
                                  else "no"]
            if certified:
                cells.append(str(r.get("negative", -1)))
            lines.append("| " + " | ".join(cells) + " |")
    return lines


def stability_lines(rows):
    lines = [
        "### Stability of the slab's in-plane equilibrium", "",
        "The gallery's slab is a thin plate (1 mm thick, 48 mm long) loaded "
        "in shear in its plane, with free faces z = +-0.5. The equilibrium "
        "the table reports is the in-plane one, symmetric about z = 0; the "
        "symmetric meshes (one hexahedron, or two mirror-image tetrahedra, "
        "through the thickness) and a symmetric load keep every Newton "
        "iterate on it. That equilibrium is unstable at the full load: the "
        "Hessian of the energy there has negative eigenvalues (lowest four at "
        f"t = 1, N = {STABILITY_N}, clamped dofs removed, from "
        "`bench/validation/fenicsx_cooks.py --case slab --sizes 8 --stability`: "
        + "; ".join(f"{e} " + ", ".join(f"{v:.2e}" for v in SLAB_EIGENVALUES[e])
                    for e in SLAB_EIGENVALUES)
        + "). It is a saddle point of the energy, not a minimum. Adding a small "
        f"out-of-plane traction on x = 48 (`Traction = {STABILITY_TRACTION}`, "
        "z component 1.6e-3 of the shear) makes vbe leave it for a state "
        "deflected out of plane with a much lower energy (u at the probe "
        "(48, 60, 0.5), potential energy at t = 1 in N mm):", "",
        "| element | N | load | u_x | u_y | u_z | potential | Newton its | step cuts |",
        "|---|---|---|---|---|---|---|---|---|"]
    for element, (plain, perturbed) in rows.items():
        for label, r in (("in-plane traction (the table's)", plain),
                         ("plus 1e-4 t in z", perturbed)):
            if r is None:
                continue
            uy = "failed" if r["uy"] is None else f"{r['uy']:.4f}"
            lines.append(f"| {element} | {STABILITY_N} | {label} | {r['ux']:.4f} | "
                         f"{uy} | {r['uz']:.4f} | {r['potential']:.4f} | "
                         f"{r['newton']} | {r['retries']} |")
    lines += ["", "So the gallery's numbers, which vbe and FEniCSx reproduce, "
              "are those of the symmetric branch: a well-defined discrete "
              "solution, but not the state a real 1 mm slab would take. "
              "The slab table's last column is vbe's own verdict on each "
              "of them: the minimum certificate (MUMPS' count of negative "
              "eigenvalues of the exact Hessian at t = 1, run with `Escape "
              "budget = 0` so that the run stays on the published branch; "
              "doc/stability.md): a published value with a nonzero count "
              "is a saddle. The shipped scene escapes it: "
              "`parameters/cooks_membrane_slab.prm` as it is ends on the "
              "buckled minimum with every linear solver. A mesh "
              "that is not mirror-symmetric breaks the symmetry in the same "
              "way: with one layer of tetrahedra (each prism of the extruded "
              "triangulation cut into three) P2 at N = 8 ends at u = (-32.3, "
              "18.5, 3.7) mm with a potential of -16.8 N mm, instead of "
              "(-14.7, 14.3, -0.007) mm and -8.6 N mm on the mirrored mesh "
              "(a manual run; that mesh is not committed). That is why "
              "`meshes/cooks_membrane_slab_tet.geo` mirrors its two layers.", ""]
    return lines


def largest_same_mesh_difference(study, results):
    worst = None
    for (element, n), r in results.items():
        same = study["same_mesh"][element].get(n)
        if r["uy"] is not None and same is not None:
            d = abs(rel(r["uy"], same))
            if worst is None or d > worst[0]:
                worst = (d, element, n)
    return worst


def plot(all_results, sizes, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, len(STUDIES), figsize=(16, 8), sharex="col")
    colours = {"Q1": "C0", "Q2": "C1", "P1": "C2", "P2": "C3"}
    for column, study in enumerate(STUDIES):
        ax, err = axes[0][column], axes[1][column]
        results = all_results[study["key"]]
        for element in study["elements"]:
            x = [dofs(study, element, n) for n in sizes
                 if results[(element, n)]["uy"] is not None]
            y = [results[(element, n)]["uy"] for n in sizes
                 if results[(element, n)]["uy"] is not None]
            ax.plot(x, y, "o-", color=colours[element], label=f"vbe {element}")
            ref = study["extrapolated"]
            err.loglog(x, [abs(v - ref) / ref for v in y], "o-",
                       color=colours[element], label=f"vbe {element}")
            same = study["same_mesh"][element]
            xs = [dofs(study, element, n) for n in sizes if n in same]
            ax.plot(xs, [same[n] for n in sizes if n in same], "x",
                    color=colours[element], markersize=9,
                    label=f"FEniCSx {element}, same mesh")
        ax.axhline(study["converged"], color="k", linewidth=0.8,
                   label=f"converged {study['converged']}")
        if study["published"]:
            for element, values in study["published"].items():
                xs = [dofs(study, element, n) for n in sizes if n in values]
                ax.plot(xs, [values[n] for n in sizes if n in values], "s:",
                        color="0.5", markerfacecolor="none",
                        label=f"gallery {element} (3D slab, free faces)")
        ax.set_xscale("log")
        ax.set_ylabel(f"u_y{study['point']}")
        ax.set_title(study["key"] + (" (3D)" if study["dim"] == 3 else
                                     " (2D plane strain)"))
        ax.grid(True, which="both", linewidth=0.3)
        ax.legend(fontsize=7)
        err.set_xlabel("displacement dofs")
        err.set_ylabel(f"|u_y - {study['extrapolated']}| / {study['extrapolated']}")
        err.grid(True, which="both", linewidth=0.3)
        err.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def report(all_results, stability, sizes, doc_dir, runtime, cpu):
    skipped = [n for n in SIZES if n not in sizes]
    slowest = max(((r["wall"], key, element, n)
                   for key, results in all_results.items()
                   for (element, n), r in results.items()))
    load = (f"; the 1-minute load average after the runs was "
            f"{min(LOAD):.1f} to {max(LOAD):.1f}"
            + (" (other jobs shared the machine, so the wall times are upper "
               "bounds)" if max(LOAD) > os.cpu_count() + 0.5 else "")) if LOAD else ""
    lines = [
        "# Validation: Cook's membrane", "",
        f"Made by `/usr/bin/python3 bench/validation/cooks_membrane.py` on "
        f"{machine_note()}, 1 MPI rank (vbe's assembly threads on both cores). "
        f"The whole study, {runs_count(sizes)} vbe runs, took "
        f"{runtime / 60:.1f} min wall and {cpu / 60:.1f} min CPU{load}. "
        "The 2D scenes are "
        "`parameters/cooks_membrane.prm` (quadrilaterals) and "
        "`parameters/cooks_membrane_tri.prm` (triangles) on the meshes "
        "`meshes/cooks_membrane_N.msh` and `meshes/cooks_membrane_tri_N.msh` "
        "(`meshes/cooks_membrane.geo`, `meshes/cooks_membrane_tri.geo`: the "
        "N x N grid of the bilinear map onto the panel (0,0), (48,44), (48,60), "
        "(0,44) mm, clamped at x = 0, a vertical shear traction of 1/16 N/mm^2 "
        "on x = 48). The 3D scenes are `parameters/cooks_membrane_slab.prm` "
        "(hexahedra) and `parameters/cooks_membrane_slab_tet.prm` "
        "(tetrahedra) on `meshes/cooks_membrane_slab_N.msh` and "
        "`meshes/cooks_membrane_slab_tet_N.msh` (`meshes/cooks_membrane_slab.geo`, "
        "`meshes/cooks_membrane_slab_tet.geo`: the same panel, 1 mm thick, "
        "z = -0.5 .. 0.5). `Mesh/File` and `Discretization/Finite element "
        "degree` are set per run. u_y is read from `probes.csv` at the final "
        "time (t = 1, full load). The reference values, their constants and "
        f"their sources are in `{REFERENCES_NOTE}`; the same-mesh FEniCSx "
        "values are made by `bench/validation/fenicsx_cooks.py`.", "",
        "Sizes: N = " + ", ".join(map(str, sizes)) + " for every element. "
        + ("None skipped (the limit was about 2 minutes per run)"
           if not skipped else "Skipped: N = " + ", ".join(map(str, skipped)))
        + f"; the slowest run, {slowest[1]} {slowest[2]} at N = {slowest[3]}, "
        f"took {slowest[0]:.0f} s.", "",
        "Relative differences are (vbe - reference) / reference. \"FEniCSx, "
        "same mesh\" is an independent computation of the same discrete "
        "problem (same energy, the same .msh file, quadrature degree and "
        "load steps), so vbe should match it to the solver tolerance. \"Converged\" is the mesh-converged value of the continuous "
        "problem.", ""]
    for study in STUDIES:
        results = all_results[study["key"]]
        lines += [f"## {study['title']}", "",
                  f"u_y at {study['point']} in mm. Converged reference: "
                  f"{study['converged_label']}."]
        if study["published"]:
            lines += ["Last column: " + study["published_label"] + "."]
        if study["key"] == "slab":
            lines += ["", SLAB_INTRO]
        lines += [""] + table(study, results, sizes) + [""]
        worst = largest_same_mesh_difference(study, results)
        if worst is not None:
            lines += [f"Largest relative difference from the same-mesh "
                      f"computation: {worst[0]:.1e} ({worst[1]}, N = {worst[2]}).", ""]
        if study["key"] == "slab":
            lines += [SLAB_QUADRATURE_NOTE, ""]
            if stability:
                lines += stability_lines(stability)
    slab = STUDIES[2]
    lines += ["![u_y and its relative error against the number of dofs]"
              "(validation.png)", "",
              "The lower plots measure the error from the Richardson "
              "extrapolation of the FEniCSx Q2 and P2 values at N = 16, 32, 64 "
              f"in 2D ({STUDIES[0]['extrapolated']} and "
              f"{STUDIES[1]['extrapolated']}; `{REFERENCES_NOTE}`, section 4) "
              f"and, for the slab, of FEniCSx Q2 at N = 16, 32, 64 "
              f"({slab['extrapolated']}; " + slab_extrapolation_note() + ").", ""]
    os.makedirs(doc_dir, exist_ok=True)
    plot(all_results, sizes, os.path.join(doc_dir, "validation.png"))
    with open(os.path.join(doc_dir, "validation.md"), "w") as f:
        f.write("\n".join(lines))


SLAB_INTRO = (
    "The code gallery's own problem (cooks_references.md, section 1): the "
    "panel as a slab 1 mm thick, z = -0.5 .. 0.5, whose faces z = +-0.5 are "
    "traction free (its `cook_membrane.cc` selects them by x instead of z, "
    "so the intended u_z = 0 is never applied), the traction 1/16 N/mm^2 "
    "on the 16 mm x 1 mm face x = 48 (1 N), 10 load steps, u_y at "
    "(48, 60, 0.5), the top corner of the loaded edge on the face z = 0.5, "
    "where `print_vertical_tip_displacement` measures it. Hexahedra: the "
    "gallery's mesh, N x N with one element through the thickness. "
    "Tetrahedra: the N x N triangulation of the 2D study extruded by 0.5 mm "
    "to either side of z = 0 with one layer, each prism cut into three "
    "tetrahedra, so two through the thickness and a mesh mirror-symmetric "
    "about z = 0 (see the stability check below for why). The scenes use "
    "MUMPS (`Linear solver/Solver = mumps`): with CG the indefinite Hessians "
    "on the way cost thousands of iterations and step cuts.")


SLAB_QUADRATURE_NOTE = (
    "On tetrahedra the two codes use different rules of the same degree 5 "
    "(basix's and deal.II's QGaussSimplex(3)), which integrate the "
    "non-polynomial energy slightly differently: at P2, N = 2, FEniCSx's "
    "u_y moves by 4.4e-6 mm from degree 5 to degree 6, so differences of "
    "some 1e-8 there are quadrature, not solver, differences.")


def slab_extrapolation():
    """Richardson extrapolation of FEniCSx Q2 on the slab at N = 16, 32, 64."""
    values = {**SAME_MESH_SLAB["Q2"], 64: SLAB_Q2_64}
    return richardson(values, [16, 32, 64])


def slab_extrapolation_note():
    limit, order = slab_extrapolation()
    p2, p2_order = richardson(SAME_MESH_SLAB["P2"], [8, 16, 32])
    return (f"observed order {order:.2f}; P2 at N = 8, 16, 32 gives {p2:.4f}, "
            f"order {p2_order:.2f}")


def runs_count(sizes):
    return (sum(len(s["elements"]) for s in STUDIES) * len(sizes)
            + (2 if STABILITY_N in sizes else 0))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--sizes", default=",".join(map(str, SIZES)),
                        help="elements per edge, comma separated (meshes must exist)")
    parser.add_argument("--doc", default=os.path.join(ROOT, "doc"),
                        help="where validation.md and validation.png go")
    parser.add_argument("--vbe", default=vbe_bench.VBE,
                        help="the vbe binary (default: $VBE or build/vbe)")
    args = parser.parse_args()
    vbe_bench.VBE = os.path.abspath(args.vbe)
    sizes = [int(s) for s in args.sizes.split(",")]
    slab = STUDIES[2]
    slab["extrapolated"] = round(slab_extrapolation()[0], 4)
    slab["converged_label"] = slab["converged_label"].replace(
        "SLAB_Q2_64", f"{SLAB_Q2_64:.4f}; Richardson extrapolation "
                      f"{slab['extrapolated']}")
    start = time.monotonic()
    all_results = {}
    with tempfile.TemporaryDirectory() as tmp:
        for study in STUDIES:
            all_results[study["key"]] = run_study(study, sizes, tmp)
        stability = (run_stability(tmp, all_results["slab"])
                     if STABILITY_N in sizes else None)
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    report(all_results, stability, sizes, args.doc, time.monotonic() - start,
           usage.ru_utime + usage.ru_stime)


if __name__ == "__main__":
    main()
