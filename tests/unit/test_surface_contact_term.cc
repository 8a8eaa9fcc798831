// The contact term between surface primitives on the global vectors
// (issue 24): a Q1 box (clamped at x = 0) squashed along z until its top
// face comes within d_hat of its bottom face, so that the barrier acts
// between primitives of one body (self contact). Along random directions
// that leave the clamped dofs alone, the gradient against central
// differences of the value and the Hessian (in a matrix whose pattern is
// the cells' plus couplings()) against central differences of the
// gradient; the same on 2 ranks (unit_contact_surface_np2; 3 ranks pass
// too). Without self
// contact the one body has no pairs. The feasible step stops the top face
// before it meets the bottom one.

#include <vbe/energy/surface_contact_term.h>
#include <vbe/experiment/scene.h>
#include <vbe/fem/discretization.h>

#include <deal.II/dofs/dof_tools.h>

#include "squashed_box.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>

namespace
{
  using namespace vbe;

  using vbe_test::d_hat;
  using vbe_test::gap;
  using vbe_test::height;
  using Squashed = vbe_test::SquashedBox;

  TEST(SurfaceContactTerm, DerivativesSelfContact)
  {
    Squashed                     s;
    const SurfaceContactTerm<3>  term(s.disc, s.parameters, 1e6, true);
    VectorType                   g;
    MatrixType                   H;
    s.disc.reinit_vector(g);
    s.disc.reinit_matrix(H, term.couplings(s.u));
    const auto v =
      term.evaluate(s.u, EvaluationLevel::hessian, HessianProjection::none);
    ASSERT_TRUE(pattern_holds(v, H));
    add_contribution(v, &g, &H);
    g.compress(dealii::VectorOperation::add);
    H.compress(dealii::VectorOperation::add);
    ASSERT_TRUE(v.feasible);
    const double d_min = term.min_distance(s.u);
    ASSERT_GT(d_min, 0.0);
    ASSERT_LT(d_min, d_hat);
    ASSERT_GT(v.value, 0.0);

    vbe_test::expect_derivatives_match(
      s, g, H,
      [&](const VectorType &x, VectorType &gradient) {
        const auto c =
          term.evaluate(x, EvaluationLevel::gradient, HessianProjection::none);
        add_contribution(c, &gradient, nullptr);
        gradient.compress(dealii::VectorOperation::add);
        return c.value;
      },
      9, 5, 1e-12);
  }

  TEST(SurfaceContactTerm, NoPairsWithinOneBodyWithoutSelfContact)
  {
    Squashed                    s;
    const SurfaceContactTerm<3> term(s.disc, s.parameters, 1e6, false);
    EXPECT_TRUE(term.couplings(s.u).empty());
    EXPECT_EQ(
      term.evaluate(s.u, EvaluationLevel::value, HessianProjection::none).value,
      0.0);
  }

  // Squashing on by twice the gap along the same field: the top face
  // would pass through the bottom one at step 1/2; the feasible step
  // stops it before, and well after 0 (ACCD reports at about 0.9 of it).
  TEST(SurfaceContactTerm, FeasibleStepStopsBeforeTheBottom)
  {
    Squashed                    s;
    const SurfaceContactTerm<3> term(s.disc, s.parameters, 1e6, true);
    VectorType                  dx;
    s.disc.reinit_vector(dx);
    for (const auto dof : s.disc.owned_dofs)
      if (!s.disc.homogeneous_constraints.is_constrained(dof) &&
          s.component_of(dof) == 2)
        dx[dof] = s.u[dof] * 2 * gap / (height - gap); // z-scaled like u
    dx.compress(dealii::VectorOperation::insert);
    const double a = term.max_feasible_step(s.u, dx, 1.0);
    EXPECT_LT(a, 0.5 + 0.1);
    EXPECT_GT(a, 0.1);
    const auto x = term.positions(s.u);
    EXPECT_EQ(x.size(), term.surface().vertices.size());
  }
} // namespace
