#include <vbe/solvers/nonlinear/rol_parameters.h>

namespace vbe
{
  namespace Patterns = dealii::Patterns;

  namespace
  {
    // The globalization, its subproblem or direction, and the line search.
    void
    declare_method_entries(dealii::ParameterHandler &prm)
    {
      prm.declare_entry(
        "Step",
        "trust_region",
        Patterns::Selection("trust_region|line_search"),
        "ROL's globalization: 'trust_region' (a step minimizing the quadratic "
        "model of E within a radius, accepted by the ratio of actual to "
        "predicted decrease; see Trust-region subproblem) or 'line_search' "
        "(a descent direction, see Line-search direction, and a line search "
        "on E).");
      prm.declare_entry(
        "Trust-region subproblem",
        "truncated_cg",
        Patterns::Selection("truncated_cg|dogleg|double_dogleg|cauchy_point"),
        "'truncated_cg': Steihaug-Toint CG on the exact Hessian, preconditioned "
        "by the Linear solver section's preconditioner (a direct solver "
        "there gives the exact inverse), stopping at the radius or at "
        "negative curvature; 'dogleg' and 'double_dogleg': between the "
        "Cauchy point and the Newton step of a full linear solve (the "
        "Newton trust region, for problems small enough for a direct "
        "solver); 'cauchy_point': steepest descent within the radius.");
      prm.declare_entry(
        "Line-search direction",
        "newton_krylov",
        Patterns::Selection("newton_krylov|newton|lbfgs|steepest_descent"),
        "'newton_krylov': preconditioned CG on the Newton system (ROL's own "
        "CG, to Krylov relative tolerance); 'newton': a full solve with the "
        "Linear solver section; 'lbfgs': limited-memory BFGS (no Hessian at "
        "all; set Maximum iterations high); 'steepest_descent': -grad E. "
        "ROL falls back to -grad E where a direction is not one of descent.");
      prm.declare_entry(
        "Line search",
        "roundoff_backtracking",
        Patterns::Selection(
          "roundoff_backtracking|backtracking|cubic_interpolation"),
        "The line search on E: 'roundoff_backtracking' (Armijo backtracking "
        "that, where E's round-off hides the decrease, accepts a step that "
        "lowers |grad E|, by half for the full step: Newton's rule, as a ROL "
        "line search), or ROL's own 'backtracking' (Armijo only) or "
        "'cubic_interpolation'. Each rejects the +inf of an infeasible "
        "trial point. Armijo constant, Backtracking factor and Maximum "
        "backtracking steps of this section apply.");
    }

    // L-BFGS's memory and ROL's own CG.
    void
    declare_inner_solver_entries(dealii::ParameterHandler &prm)
    {
      prm.declare_entry("L-BFGS memory",
                        "10",
                        Patterns::Integer(1, 200),
                        "Pairs (s, y) kept by L-BFGS.");
      prm.declare_entry("Krylov relative tolerance",
                        "1e-4",
                        Patterns::Double(1e-14, 1),
                        "Relative residual at which ROL's CG (truncated_cg, "
                        "newton_krylov) stops.");
      prm.declare_entry("Krylov iteration limit",
                        "200",
                        Patterns::Integer(1),
                        "CG iterations per ROL iteration.");
    }

    // The trust-region radius.
    void
    declare_radius_entries(dealii::ParameterHandler &prm)
    {
      prm.declare_entry(
        "Initial radius",
        "1",
        Patterns::Double(0),
        "Trust-region radius at the start of each time step, in ROL's "
        "trust-region norm: the Euclidean norm of the displacement (m) for "
        "dogleg, double_dogleg and cauchy_point; for truncated_cg the "
        "preconditioner's norm sqrt(s^T P^-1 s), P = S H^-1 with S the "
        "round-off scale of E at the start, so that 1 bounds the model's "
        "decrease by about S/2: a step may change E by about its own size. "
        "0: unbounded (the subproblem's full step first); where truncated "
        "CG meets negative curvature it then steps to an unbounded "
        "boundary, and the radius cannot shrink back in time "
        "(doc/solvers.md measures both).");
      prm.declare_entry("Maximum radius",
                        "0",
                        Patterns::Double(0),
                        "Largest trust-region radius, in the same norm. "
                        "0: unbounded.");
    }

    // What the Linear solver section solves for ROL.
    void
    declare_solver_matrix_entry(dealii::ParameterHandler &prm)
    {
      prm.declare_entry(
        "Solver matrix",
        "hessian",
        Patterns::Selection("hessian|projected"),
        "The matrix the Linear solver section factors or preconditions for "
        "ROL (its precond and the Newton step of dogleg and newton): "
        "'hessian' (the matrix of Hessian projection, the one ROL's model "
        "uses; where its inverse turns out not to be positive, v^T H^-1 v "
        "<= 0, the projected one takes over for the rest of the time step, "
        "counted in projected_fallbacks) or 'projected' (the elastic "
        "tangent made positive semi-definite at each quadrature point from "
        "the start: one more assembly per iteration unless Hessian "
        "projection already projects).");
    }

    // ROL's own output.
    void
    declare_output_entry(dealii::ParameterHandler &prm)
    {
      prm.declare_entry("Output level",
                        "0",
                        Patterns::Integer(0, 3),
                        "ROL's own iteration table on standard output "
                        "(rank 0): 0 none, 1 a line per iteration, 2-3 more.");
    }
  } // namespace

  void
  RolParameters::declare_parameters(dealii::ParameterHandler &prm)
  {
    in_subsection(prm, "ROL", [&]() {
      // In this order: doc/parameters.md lists the entries as declared.
      declare_method_entries(prm);
      declare_inner_solver_entries(prm);
      declare_radius_entries(prm);
      declare_solver_matrix_entry(prm);
      declare_output_entry(prm);
    });
  }

  void
  RolParameters::parse_parameters(dealii::ParameterHandler &prm,
                                  const ParseContext &)
  {
    in_subsection(prm, "ROL", [&]() {
      step              = prm.get("Step");
      subproblem        = prm.get("Trust-region subproblem");
      direction         = prm.get("Line-search direction");
      line_search       = prm.get("Line search");
      lbfgs_memory      = prm.get_integer("L-BFGS memory");
      krylov_tolerance  = prm.get_double("Krylov relative tolerance");
      krylov_iterations = prm.get_integer("Krylov iteration limit");
      initial_radius    = prm.get_double("Initial radius");
      maximum_radius    = prm.get_double("Maximum radius");
      solver_matrix     = prm.get("Solver matrix");
      output_level      = prm.get_integer("Output level");
    });
  }

  std::string
  RolParameters::rol_subproblem_name() const
  {
    if (subproblem == "dogleg")
      return "Dogleg";
    if (subproblem == "double_dogleg")
      return "Double Dogleg";
    if (subproblem == "cauchy_point")
      return "Cauchy Point";
    return "Truncated CG";
  }

  std::string
  RolParameters::rol_direction_name() const
  {
    if (direction == "newton")
      return "Newton's Method";
    if (direction == "lbfgs")
      return "Quasi-Newton Method";
    if (direction == "steepest_descent")
      return "Steepest Descent";
    return "Newton-Krylov";
  }

  std::string
  RolParameters::rol_line_search_name() const
  {
    return line_search == "cubic_interpolation" ? "Cubic Interpolation" :
                                                  "Backtracking";
  }

  bool
  RolParameters::uses_preconditioner() const
  {
    return step == "trust_region" ? subproblem == "truncated_cg" :
                                    direction == "newton_krylov";
  }
} // namespace vbe
