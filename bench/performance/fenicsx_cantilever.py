#!/usr/bin/python3
"""The peer: the bench cantilever in FEniCSx 0.5 (python3-dolfinx), the same
incremental potential as vbe (compressible Neo-Hookean
mu/2 (I_C - 3) - mu ln J + lambda/2 (ln J)^2, consistent mass, gravity,
backward Euler with the predictor chi_n = x_n + dt v_n as initial guess),
the same mesh, quadrature (Gauss, p+1 points per direction) and stopping
test (|g| <= rtol |g_0|). Prints one JSON line per run.

    mpirun -np N /usr/bin/python3 fenicsx_cantilever.py --k 8 --solver gamg
"""
import argparse
import json
import resource
import time

import numpy as np
import ufl
from dolfinx import fem, mesh
from dolfinx.fem.petsc import NonlinearProblem
from dolfinx.nls.petsc import NewtonSolver
from mpi4py import MPI
from petsc4py import PETSc


def rigid_body_modes(V):
    """Translations and rotations as a PETSc near-null space (for GAMG)."""
    x = V.tabulate_dof_coordinates()
    bs = V.dofmap.index_map_bs
    n_local = V.dofmap.index_map.size_local
    vectors = [fem.Function(V) for _ in range(6)]
    arrays = [v.vector.array for v in vectors]
    points = x[:n_local]
    for d in range(3):
        arrays[d][d::bs][:n_local] = 1.0
    arrays[3][0::bs][:n_local] = -points[:, 1]
    arrays[3][1::bs][:n_local] = points[:, 0]
    arrays[4][0::bs][:n_local] = points[:, 2]
    arrays[4][2::bs][:n_local] = -points[:, 0]
    arrays[5][2::bs][:n_local] = points[:, 1]
    arrays[5][1::bs][:n_local] = -points[:, 2]
    basis = [v.vector for v in vectors]
    for b in basis:
        b.assemble()
    # GAMG wants an orthonormal basis.
    for i, b in enumerate(basis):
        for c in basis[:i]:
            b.axpy(-b.dot(c), c)
        b.normalize()
    # The PETSc vectors wrap the Functions' memory: the Functions must live
    # as long as the null space (else GAMG reads freed memory).
    return PETSc.NullSpace().create(vectors=basis), vectors


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--k", type=int, required=True)
    parser.add_argument("--degree", type=int, default=1)
    parser.add_argument("--solver", choices=["gamg", "mumps"], default="gamg")
    parser.add_argument("--steps", type=int, default=3)
    parser.add_argument("--dt", type=float, default=0.01)
    parser.add_argument("--rtol", type=float, default=1e-8)
    parser.add_argument("--petsc", action="append", default=[],
                        help="extra PETSc option for the Newton KSP, key=value")
    args = parser.parse_args()
    comm = MPI.COMM_WORLD
    k = args.k
    domain = mesh.create_box(comm, [np.array([0.0, 0.0, 0.0]),
                                    np.array([1.0, 0.2, 0.2])],
                             [5 * k, k, k], mesh.CellType.hexahedron)
    V = fem.VectorFunctionSpace(domain, ("Lagrange", args.degree))
    E, nu, rho = 1e6, 0.3, 1000.0
    mu = E / (2 * (1 + nu))
    lmbda = E * nu / ((1 + nu) * (1 - 2 * nu))
    g = fem.Constant(domain, PETSc.ScalarType((0.0, 0.0, -9.81)))
    dt = args.dt

    u = fem.Function(V)        # x_{n+1} - X, the unknown
    u_n = fem.Function(V)      # x_n - X
    v_n = fem.Function(V)      # v_n
    chi = fem.Function(V)      # predictor
    # basix Gauss-Jacobi: degree 2p+1 gives p+1 points per direction.
    dx = ufl.Measure("dx", domain=domain,
                     metadata={"quadrature_degree": 2 * args.degree + 1})
    F = ufl.Identity(3) + ufl.grad(u)
    J = ufl.det(F)
    psi = mu / 2 * (ufl.tr(F.T * F) - 3) - mu * ufl.ln(J) \
        + lmbda / 2 * ufl.ln(J) ** 2
    energy = psi * dx + rho / (2 * dt * dt) * ufl.inner(u - chi, u - chi) * dx \
        - rho * ufl.inner(g, u) * dx
    residual = ufl.derivative(energy, u, ufl.TestFunction(V))
    jacobian = ufl.derivative(residual, u, ufl.TrialFunction(V))

    clamped = mesh.locate_entities_boundary(
        domain, 2, lambda x: np.isclose(x[0], 0.0))
    dofs = fem.locate_dofs_topological(V, 2, clamped)
    bc = fem.dirichletbc(np.zeros(3, dtype=PETSc.ScalarType), dofs, V)

    problem = NonlinearProblem(residual, u, bcs=[bc], J=jacobian)
    solver = NewtonSolver(comm, problem)
    solver.convergence_criterion = "residual"
    solver.rtol = args.rtol
    solver.atol = 1e-10
    solver.max_it = 50
    solver.report = False
    ksp = solver.krylov_solver
    opts = PETSc.Options()
    prefix = ksp.getOptionsPrefix()
    if args.solver == "gamg":
        opts[f"{prefix}ksp_type"] = "cg"
        opts[f"{prefix}ksp_rtol"] = 1e-8
        opts[f"{prefix}pc_type"] = "gamg"
        opts[f"{prefix}pc_gamg_type"] = "agg"
        opts[f"{prefix}pc_gamg_agg_nsmooths"] = 1
        opts[f"{prefix}mg_levels_ksp_type"] = "chebyshev"
        opts[f"{prefix}mg_levels_pc_type"] = "jacobi"
    else:
        opts[f"{prefix}ksp_type"] = "preonly"
        opts[f"{prefix}pc_type"] = "lu"
        opts[f"{prefix}pc_factor_mat_solver_type"] = "mumps"
    for option in args.petsc:
        key, _, value = option.partition("=")
        opts[f"{prefix}{key}"] = value
    ksp.setFromOptions()
    if args.solver == "gamg":
        problem_matrix = solver.A if hasattr(solver, "A") else None
        if problem_matrix is not None:
            near_null_space, keep_alive = rigid_body_modes(V)
            problem_matrix.setNearNullSpace(near_null_space)

    tip = np.array([[1.0, 0.1, 0.1]])
    times, iterations, krylov = [], [], []
    for _ in range(args.steps):
        start = time.perf_counter()
        chi.x.array[:] = u_n.x.array + dt * v_n.x.array
        u.x.array[:] = chi.x.array
        its, converged = solver.solve(u)
        u.x.scatter_forward()
        v_n.x.array[:] = (u.x.array - u_n.x.array) / dt
        u_n.x.array[:] = u.x.array
        comm.Barrier()
        times.append(time.perf_counter() - start)
        iterations.append(int(its))
        krylov.append(ksp.getIterationNumber())
        if not converged:
            break

    # Tip displacement, gathered on rank 0.
    from dolfinx import geometry
    tree = geometry.BoundingBoxTree(domain, domain.topology.dim)
    candidates = geometry.compute_collisions(tree, tip)
    colliding = geometry.compute_colliding_cells(domain, candidates, tip)
    value = None
    if len(colliding.links(0)) > 0:
        value = u.eval(tip, colliding.links(0)[:1]).tolist()
    values = comm.gather(value, root=0)
    rss = comm.allreduce(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss,
                         op=MPI.SUM)
    if comm.rank == 0:
        tip_value = next(v for v in values if v is not None)
        print(json.dumps({
            "code": "fenicsx", "solver": args.solver, "k": k,
            "degree": args.degree,
            "dofs": V.dofmap.index_map.size_global * 3,
            "ranks": comm.size, "seconds_per_step": times,
            "newton_iterations": iterations, "tip": tip_value,
            "last_krylov_iterations": krylov,
            "peak_rss_mb": rss / 1024.0}))


if __name__ == "__main__":
    main()
