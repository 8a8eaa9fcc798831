#include <vbe/solvers/nonlinear/nonlinear_solver_parameters.h>

namespace vbe
{
  namespace Patterns = dealii::Patterns;

  namespace
  {
    // Entries every backend uses: the stopping test and the start.
    void
    declare_common_entries(dealii::ParameterHandler &prm)
    {
      prm.declare_entry(
        "Convergence test",
        "relative_gradient",
        Patterns::Selection("gradient|relative_gradient|step"),
        "The solver's own stopping test: 'gradient': |g| <= Tolerance; "
        "'relative_gradient': |g| <= Tolerance * |g_0| (g_0 at the initial "
        "guess); 'step': max|dx| / dt <= Tolerance * (size of the body). "
        "In every case |g| <= Absolute tolerance also stops. |g| is the "
        "Euclidean norm of the gradient over the free dofs, in N.");
      prm.declare_entry("Tolerance",
                        "1e-8",
                        Patterns::Double(0),
                        "Tolerance of the convergence test.");
      prm.declare_entry("Absolute tolerance",
                        "1e-10",
                        Patterns::Double(0),
                        "Gradient norm (N) below which every test stops.");
      prm.declare_entry("Maximum iterations",
                        "50",
                        Patterns::Integer(1),
                        "Iterations per step before the step counts as "
                        "failed (and is retried with a smaller dt).");
      prm.declare_entry("Initial guess",
                        "predictor",
                        Patterns::Selection("previous|predictor"),
                        "Start of each minimization: 'previous' x_n or "
                        "'predictor' chi_n = x_n + dt v_n (falls back to "
                        "x_n where chi_n is infeasible).");
      prm.declare_entry(
        "Hessian projection",
        "none",
        Patterns::Selection("none|quadrature_point|element"),
        "Make the elastic tangent positive semi-definite before Newton "
        "solves with it: 'none' (exact Hessian); 'quadrature_point' (clamp "
        "the negative eigenvalues of the dim^2 x dim^2 tangent dP/dF, with "
        "the analytic eigensystem where the model has one); 'element' "
        "(clamp those of each assembled elastic cell matrix). Without "
        "projection, an indefinite Hessian triggers the fallback chain: "
        "projected Hessian, then H + w M with growing w, then -g.");
      prm.declare_entry("Iteration log",
                        "",
                        Patterns::Anything(),
                        "File name (in the output directory) of a CSV with "
                        "one row per Newton iteration; empty: none.");
    }

    // Newton's own: fallback chain and backtracking line search.
    void
    declare_newton_entries(dealii::ParameterHandler &prm)
    {
      prm.declare_entry(
        "Iteration budget",
        "0",
        Patterns::Integer(0, 1000),
        "Newton only. 0: iterate until the convergence test holds. k > 0: "
        "accept the iterate after at most k Newton iterations per step, "
        "converged or not (a fixed budget, as interactive codes use); such "
        "steps have converged = 0 in statistics.csv. A step that fails "
        "within the budget (no descent, non-finite values) is still retried.");
      prm.declare_entry("Regularization attempts",
                        "4",
                        Patterns::Integer(0, 20),
                        "Fallback: how many times to try H + w M (M the mass "
                        "matrix, w growing by 10 from 1e-3 |H|/|M|) before "
                        "taking the gradient direction.");
      prm.declare_entry("Armijo constant",
                        "1e-4",
                        Patterns::Double(0, 0.5),
                        "Sufficient decrease constant c of the backtracking "
                        "line search (Newton's and ROL's): E(x + a dx) <= "
                        "E(x) + c a g.dx.");
      prm.declare_entry("Backtracking factor",
                        "0.5",
                        Patterns::Double(0.01, 0.99),
                        "Factor by which the line search (Newton's and "
                        "ROL's backtracking) shrinks the step.");
      prm.declare_entry("Maximum backtracking steps",
                        "40",
                        Patterns::Integer(1),
                        "Line-search reductions before the iteration fails "
                        "(ROL: its line search's evaluation limit).");
    }
  } // namespace

  void
  NonlinearSolverParameters::declare_parameters(dealii::ParameterHandler &prm)
  {
    in_subsection(prm, "Nonlinear solver", [&]() {
      prm.declare_entry("Backend",
                        "newton",
                        Patterns::Selection("newton|kinsol|rol"),
                        "Minimizer of the incremental potential: 'newton' "
                        "(Newton with an energy line search, the reference), "
                        "'kinsol' (SUNDIALS KINSOL on grad E = 0; see the "
                        "KINSOL subsection) or 'rol' (Trilinos ROL's trust "
                        "region or line search on E; see the ROL "
                        "subsection).");
      KinsolParameters::declare_parameters(prm);
      RolParameters::declare_parameters(prm);
      CertificateParameters::declare_parameters(prm);
      declare_common_entries(prm);
      declare_newton_entries(prm);
    });
  }

  void
  NonlinearSolverParameters::parse_parameters(dealii::ParameterHandler &prm,
                                              const ParseContext &context)
  {
    in_subsection(prm, "Nonlinear solver", [&]() {
      backend                 = prm.get("Backend");
      convergence_test        = prm.get("Convergence test");
      tolerance               = prm.get_double("Tolerance");
      absolute_tolerance      = prm.get_double("Absolute tolerance");
      max_iterations          = prm.get_integer("Maximum iterations");
      initial_guess           = prm.get("Initial guess");
      hessian_projection      = prm.get("Hessian projection");
      armijo_constant         = prm.get_double("Armijo constant");
      backtracking_factor     = prm.get_double("Backtracking factor");
      max_backtracking_steps  = prm.get_integer("Maximum backtracking steps");
      iteration_log           = prm.get("Iteration log");
      regularization_attempts = prm.get_integer("Regularization attempts");
      iteration_budget        = prm.get_integer("Iteration budget");
      kinsol.parse_parameters(prm, context);
      rol.parse_parameters(prm, context);
      certificate.parse_parameters(prm, context);
    });
    if (certificate.check == "every_iteration" && backend != "newton")
      context.fail("Nonlinear solver/Minimum certificate/Check",
                   "'every_iteration' logs Newton's factorizations "
                   "(Backend = " + backend + ")");
    if (iteration_budget > 0 && backend != "newton")
      context.fail("Nonlinear solver/Iteration budget",
                   "is a Newton option (Backend = " + backend + ")");
  }
} // namespace vbe
