#include <vbe/solvers/nonlinear/kinsol_parameters.h>

namespace vbe
{
  namespace Patterns = dealii::Patterns;

  void
  KinsolParameters::declare_parameters(dealii::ParameterHandler &prm)
  {
    in_subsection(prm, "KINSOL", [&]() {
      prm.declare_entry(
        "Strategy",
        "linesearch",
        Patterns::Selection("newton|linesearch|picard|fixed_point"),
        "'newton': full Newton steps, no globalization; 'linesearch': Newton "
        "with KINSOL's line search on 1/2 |D_F grad E|^2 (it cannot see E, so "
        "it may accept steps that raise the energy and can stall at "
        "saddles); 'picard': the Hessian of the first setup is kept (chord "
        "iteration); 'fixed_point': u <- u - H(u_0)^-1 grad E(u) with "
        "Anderson acceleration of the given depth.");
      prm.declare_entry("Anderson subspace size",
                        "0",
                        Patterns::Integer(0, 50),
                        "Depth of Anderson acceleration for picard and "
                        "fixed_point (0: none).");
      prm.declare_entry("Maximum setup calls",
                        "1",
                        Patterns::Integer(0),
                        "Newton iterations between Jacobian setups "
                        "(1: a fresh Hessian every iteration; 0: KINSOL's "
                        "default of 10; larger values reuse the Hessian and "
                        "its factorization, a modified Newton method).");
      prm.declare_entry("Function tolerance",
                        "0",
                        Patterns::Double(0),
                        "KINSOL's stopping tolerance on the scaled max norm "
                        "of grad E. 0: derived from Convergence test and "
                        "Tolerance so that KINSOL's test implies ours "
                        "(target l2 norm / sqrt(number of dofs)).");
      prm.declare_entry("Step tolerance",
                        "1e-14",
                        Patterns::Double(0),
                        "KINSOL's stopping tolerance on the scaled step "
                        "length.");
      prm.declare_entry("Maximum Newton step",
                        "0",
                        Patterns::Double(0),
                        "Largest scaled Newton step KINSOL takes (0: its "
                        "default, 1000 |D_u u_0|).");
      prm.declare_entry("Physical scaling",
                        "true",
                        Patterns::Bool(),
                        "Scale u by 1/(body size) and grad E by 1/|grad E "
                        "at the initial guess|_inf, so KINSOL's norms are "
                        "dimensionless; false: unit scaling.");
      prm.declare_entry("Maximum beta failures",
                        "0",
                        Patterns::Integer(0),
                        "Line-search beta-condition failures allowed (0: "
                        "KINSOL's default of 10).");
    });
  }

  void
  KinsolParameters::parse_parameters(dealii::ParameterHandler &prm,
                                     const ParseContext &)
  {
    in_subsection(prm, "KINSOL", [&]() {
      strategy              = prm.get("Strategy");
      anderson_subspace     = prm.get_integer("Anderson subspace size");
      maximum_setup_calls   = prm.get_integer("Maximum setup calls");
      function_tolerance    = prm.get_double("Function tolerance");
      step_tolerance        = prm.get_double("Step tolerance");
      maximum_newton_step   = prm.get_double("Maximum Newton step");
      physical_scaling      = prm.get_bool("Physical scaling");
      maximum_beta_failures = prm.get_integer("Maximum beta failures");
    });
  }
} // namespace vbe
