#include <vbe/solvers/linear/linear_solver_parameters.h>

namespace vbe
{
  namespace Patterns = dealii::Patterns;

  namespace
  {
    // The solver and its preconditioner.
    void
    declare_solver_choice(dealii::ParameterHandler &prm)
    {
      prm.declare_entry("Solver",
                        "auto",
                        Patterns::Selection("auto|klu|mumps|cg|gmres"),
                        "Trilinos solver of the Newton systems: 'auto' "
                        "(the measured fastest: 'mumps' below 'Direct solver "
                        "limit' dofs, 'cg' above, with 'amg' for degree 1 "
                        "and 'pmg' for higher degrees; see "
                        "doc/performance.md), 'klu' "
                        "(Amesos KLU, sparse direct; gathers the matrix on "
                        "one rank), 'mumps' (MUMPS, parallel sparse direct, "
                        "symmetric LDL^T; positive definite mode when the "
                        "Hessian is projected), 'cg' (AztecOO conjugate gradients: needs a "
                        "positive definite Hessian, so use it with a Hessian "
                        "projection or rely on the fallback chain), 'gmres' "
                        "(AztecOO GMRES(100)).");
      prm.declare_entry("Preconditioner",
                        "amg",
                        Patterns::Selection("amg|pmg|ilu|ic|ssor|jacobi"),
                        "Preconditioner of cg/gmres: 'amg' (Trilinos ML "
                        "smoothed aggregation with the rigid-body modes as "
                        "near-null space), 'pmg' (p-multigrid for degree >= "
                        "2: a Chebyshev smoother on the Q_p Hessian and 'amg' "
                        "on its Galerkin Q1 operator; 'amg' for degree 1), 'ilu' / 'ic' (Ifpack incomplete "
                        "LU / Cholesky, per rank), 'ssor' (omega = 1.2), "
                        "'jacobi'.");
    }

    // When cg/gmres stop, and the inexact-Newton forcing term.
    void
    declare_krylov_entries(dealii::ParameterHandler &prm)
    {
      prm.declare_entry("Relative tolerance",
                        "1e-8",
                        Patterns::Double(0, 1),
                        "cg/gmres stop at |b - A x| <= this * |b|.");
      prm.declare_entry("Maximum iterations",
                        "1000",
                        Patterns::Integer(1),
                        "cg/gmres iterations before the solve counts as "
                        "failed (Newton then falls back).");
      prm.declare_entry(
        "Forcing term",
        "eisenstat_walker",
        Patterns::Selection("fixed|eisenstat_walker"),
        "Inexact Newton: 'fixed' uses Relative tolerance in every solve; "
        "'eisenstat_walker' ties it to the Newton residual (Eisenstat & "
        "Walker 1996, choice 2: eta_k = 0.9 (|g_k| / |g_k-1|)^2, safeguarded, "
        "in [Relative tolerance, 0.1]) and to the stopping test: the first "
        "solve asks for the square root of the reduction the test wants "
        "(sqrt(Tolerance) for relative_gradient), and the solve after which "
        "the model expects the test to pass for half of what it leaves of "
        "the test's |g|.");
    }

    // The ML AMG hierarchy: when it is rebuilt and how it smooths.
    void
    declare_amg_entries(dealii::ParameterHandler &prm)
    {
      prm.declare_entry("AMG reuse",
                        "adaptive",
                        Patterns::Selection("adaptive|interval"),
                        "When the AMG hierarchy is rebuilt: 'adaptive' keeps "
                        "it across Newton iterations and time steps until a "
                        "solve needs more than 'AMG rebuild factor' times "
                        "the CG iterations per decade of residual reduction "
                        "of the first solve after the last rebuild (or "
                        "fails, which rebuilds and retries at once); "
                        "'interval' rebuilds every 'AMG rebuild interval' "
                        "setups.");
      prm.declare_entry("AMG rebuild interval",
                        "1",
                        Patterns::Integer(1),
                        "With AMG reuse = interval: rebuild the AMG hierarchy "
                        "every n-th Newton iteration (counted over the whole "
                        "run); in between, the previous hierarchy "
                        "preconditions the new matrix.");
      prm.declare_entry("AMG rebuild factor",
                        "1.5",
                        Patterns::Double(1),
                        "With AMG reuse = adaptive: the growth of the CG "
                        "iterations per decade that triggers a rebuild.");
      prm.declare_entry("AMG aggregation threshold",
                        "0",
                        Patterns::Double(0, 1),
                        "ML smoothed aggregation drops couplings weaker than "
                        "this (relative to the diagonal) when it forms "
                        "aggregates.");
      prm.declare_entry("AMG smoother sweeps",
                        "2",
                        Patterns::Integer(1, 10),
                        "Degree of the Chebyshev smoother (or number of "
                        "sweeps of the other smoothers) on each level.");
      prm.declare_entry(
        "AMG smoother type",
        "Chebyshev",
        Patterns::Selection("Chebyshev|symmetric Gauss-Seidel|Jacobi"),
        "ML smoother on each level.");
    }

    // Preconditioner = pmg.
    void
    declare_p_multigrid_entries(dealii::ParameterHandler &prm)
    {
      prm.declare_entry("P-multigrid smoother degree",
                        "3",
                        Patterns::Integer(1, 20),
                        "Preconditioner = pmg: degree of the Chebyshev "
                        "smoother (Jacobi-preconditioned) before and after "
                        "the Q1 correction.");
      prm.declare_entry("P-multigrid smoothing range",
                        "15",
                        Patterns::Double(1.5),
                        "Preconditioner = pmg: the smoother damps the "
                        "eigenvalues of D^-1 H in [lambda_max / range, "
                        "lambda_max]; the Q1 correction takes the rest.");
      prm.declare_entry("P-multigrid coarse sweeps",
                        "3",
                        Patterns::Integer(1, 10),
                        "Preconditioner = pmg: 'AMG smoother sweeps' of the "
                        "ML V-cycle on the Q1 level (the other AMG entries "
                        "apply as they are). 3 keeps the CG iterations "
                        "within 30% from 10k to 526k Q2 dofs, 2 does not "
                        "(doc/solvers.md).");
      prm.declare_entry("P-multigrid coarse cycles",
                        "2",
                        Patterns::Integer(1, 20),
                        "Preconditioner = pmg: ML V-cycles per Q1 "
                        "correction, each on the last one's residual (a "
                        "symmetric preconditioner for any count, nearer "
                        "the exact Q1 solve with each). At 526k Q2 dofs "
                        "(matrix-free) 1, 2 and 3 took 5.2, 3.7 and 3.4 CG "
                        "iterations per Newton iteration, 2 and 3 the same "
                        "time per step, 12% less than 1 "
                        "(doc/matrix_free.md).");
    }

    // MUMPS and where 'auto' switches from it to CG.
    void
    declare_direct_solver_entries(dealii::ParameterHandler &prm)
    {
      prm.declare_entry("MUMPS ordering",
                        "metis",
                        Patterns::Selection("metis|pord|amd"),
                        "Fill-reducing ordering of Solver = mumps: 'metis' "
                        "(METIS nested dissection, computed by vbe and handed "
                        "to MUMPS, whose Debian build has no METIS), 'pord' "
                        "(MUMPS' own nested multisection), 'amd' "
                        "(approximate minimum degree).");
      prm.declare_entry("Direct solver limit",
                        "0",
                        Patterns::Integer(0),
                        "Solver = auto: direct (MUMPS) below this many dofs, "
                        "CG (AMG, or pmg for degree >= 2) from there on. 0: "
                        "the measured default "
                        "(1000 dofs; doc/performance.md).");
    }

    // The matrix-free Newton systems.
    void
    declare_matrix_free_entries(dealii::ParameterHandler &prm)
    {
      prm.declare_entry(
        "Matrix free",
        "auto",
        Patterns::Selection("auto|on|off"),
        "Newton's systems without the Hessian matrix: CG on H v computed "
        "cell by cell from the tangent cached at the quadrature points, "
        "preconditioned by a multigrid on matrix-free levels (degrees p, "
        "p/2, ..., 1, and the coarser meshes of a refined mesh: 'Matrix "
        "free mesh levels'; Chebyshev smoothing; ML on the coarsest, "
        "assembled Q1 level). "
        "Hexahedra only, with the elastic, inertia (consistent mass), "
        "gravity and load terms, Hessian projection none or "
        "quadrature_point, the newton backend. 'on': always (an error "
        "where it does not apply), 'off': never, 'auto': with Solver = auto, "
        "where measured faster than the assembled Hessian (degree >= 2 from "
        "'Matrix free limit' dofs; doc/matrix_free.md).");
      prm.declare_entry("Matrix free limit",
                        "0",
                        Patterns::Integer(0),
                        "Matrix free = auto: from this many dofs on. 0: the "
                        "measured default (doc/matrix_free.md).");
      prm.declare_entry(
        "Matrix free mesh levels",
        "true",
        Patterns::Bool(),
        "Matrix free: where the mesh is a uniform refinement of its coarse "
        "mesh (Mesh/Global refinements > 0, hexahedra, straight-sided), the "
        "multigrid goes down the refinements at the element's degree, then "
        "p, p/2, ..., 1 on the coarse mesh, where ML solves (geometric "
        "levels, each with the tangent at the displacement interpolated to "
        "it). false, or without such a mesh: the degrees on the mesh itself "
        "and ML on its Q1 level. On the Q2 bench cantilever true is faster "
        "and holds less at every size measured, with CG counts flat from "
        "70k to 10.5M dofs (doc/matrix_free.md).");
    }
  } // namespace

  void
  LinearSolverParameters::declare_parameters(dealii::ParameterHandler &prm)
  {
    in_subsection(prm, "Linear solver", [&]() {
      // In this order: doc/parameters.md lists the entries as declared.
      declare_solver_choice(prm);
      declare_krylov_entries(prm);
      declare_amg_entries(prm);
      declare_p_multigrid_entries(prm);
      declare_direct_solver_entries(prm);
      declare_matrix_free_entries(prm);
    });
  }

  void
  LinearSolverParameters::parse_parameters(dealii::ParameterHandler &prm,
                                           const ParseContext &)
  {
    in_subsection(prm, "Linear solver", [&]() {
      solver               = prm.get("Solver");
      preconditioner       = prm.get("Preconditioner");
      relative_tolerance   = prm.get_double("Relative tolerance");
      max_iterations       = prm.get_integer("Maximum iterations");
      forcing_term         = prm.get("Forcing term");
      amg_reuse            = prm.get("AMG reuse");
      amg_rebuild_interval = prm.get_integer("AMG rebuild interval");
      amg_rebuild_factor   = prm.get_double("AMG rebuild factor");
      amg_aggregation_threshold = prm.get_double("AMG aggregation threshold");
      amg_smoother_sweeps  = prm.get_integer("AMG smoother sweeps");
      amg_smoother_type    = prm.get("AMG smoother type");
      pmg_smoother_degree  = prm.get_integer("P-multigrid smoother degree");
      pmg_smoothing_range  = prm.get_double("P-multigrid smoothing range");
      pmg_coarse_sweeps    = prm.get_integer("P-multigrid coarse sweeps");
      pmg_coarse_cycles    = prm.get_integer("P-multigrid coarse cycles");
      mumps_ordering       = prm.get("MUMPS ordering");
      auto_direct_limit    = prm.get_integer("Direct solver limit");
      matrix_free          = prm.get("Matrix free");
      matrix_free_limit    = prm.get_integer("Matrix free limit");
      matrix_free_mesh_levels = prm.get_bool("Matrix free mesh levels");
    });
  }
} // namespace vbe
