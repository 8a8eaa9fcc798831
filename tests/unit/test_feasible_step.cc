// The bounded feasible step: the exact step to J = 0 where it lies below
// the limit, infinity where it does not; the cheap exclusion test must
// never hide a root below the limit.

#include <vbe/energy/feasible_step.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace
{
  using namespace vbe;

  template <int dim>
  void
  check_random_pairs()
  {
    std::mt19937                           rng(11);
    std::uniform_real_distribution<double> uniform(-1.0, 1.0);
    unsigned int                           below = 0, above = 0;
    for (unsigned int trial = 0; trial < 20000; ++trial)
      {
        dealii::Tensor<2, dim> F, dF;
        const double scale = std::pow(10.0, -3.0 + 4.0 * (trial % 5) / 4.0);
        for (unsigned int i = 0; i < dim; ++i)
          for (unsigned int j = 0; j < dim; ++j)
            {
              F[i][j]  = (i == j ? 1.0 : 0.0) + 0.3 * uniform(rng);
              dF[i][j] = scale * uniform(rng);
            }
        if (!(dealii::determinant(F) > 0.1))
          continue;
        const double exact   = step_to_zero_jacobian(F, dF);
        const double bounded = step_to_zero_jacobian_below(F, dF, 1.0);
        if (exact < 1.0)
          {
            EXPECT_EQ(bounded, exact);
            ++below;
          }
        else
          {
            EXPECT_TRUE(std::isinf(bounded)) << exact;
            ++above;
          }
      }
    // Both branches are exercised.
    EXPECT_GT(below, 100u);
    EXPECT_GT(above, 100u);
  }

  TEST(FeasibleStep, BoundedStepIsExactBelowTheLimit2D)
  {
    check_random_pairs<2>();
  }

  TEST(FeasibleStep, BoundedStepIsExactBelowTheLimit3D)
  {
    check_random_pairs<3>();
  }
} // namespace
