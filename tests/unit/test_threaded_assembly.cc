// The cell passes run on threads (WorkStream) with a serial copier in cell
// order, so the sums are formed in the same order whatever the thread
// count. What still changes is the last bits of each cell's geometry:
// deal.II's FEValues reuses the Jacobians of the previous cell on a
// translated copy of it, and which cells a thread meets in a row depends on
// the thread count. So value, gradient, Hessian and feasible step with two
// threads must equal those with one to round-off: a relative 1e-12 (the
// geometry differs by a few eps, amplified by cancellation in psi near
// F = I at most by |E pieces| / |E| ~ 1e2 here). And 'Solver = auto'
// resolves as documented.

#include <vbe/solvers/linear/linear_solver.h>

#include "deformed_cantilever.h"

#include <deal.II/base/multithread_info.h>

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <thread>

namespace
{
  using namespace vbe;

  struct Evaluation
  {
    PotentialValue      value;
    std::vector<double> gradient, hessian_times_d;
    double              feasible_step = 0;
  };

  /** A Q2 cantilever with every term, at a random deformation. */
  struct Fixture : vbe_test::DeformedCantilever
  {
    Fixture()
      : DeformedCantilever(vbe_test::CantileverShape{
          /*degree*/ 2, /*along*/ 8, /*across*/ 3, /*length*/ 1.0,
          /*width*/ 0.3, /*seed*/ 3, /*amplitude*/ 0.01})
    {}

    Evaluation
    evaluate_with_threads(const unsigned int threads)
    {
      dealii::MultithreadInfo::set_thread_limit(threads);
      VectorType g, Hd, step(direction);
      disc.reinit_vector(g);
      disc.reinit_vector(Hd);
      MatrixType H;
      disc.reinit_matrix(H);
      Evaluation e;
      e.value = potential.evaluate(u, EvaluationLevel::hessian, &g, &H);
      H.vmult(Hd, direction);
      for (const auto i : g.locally_owned_elements())
        {
          e.gradient.push_back(g[i]);
          e.hessian_times_d.push_back(Hd[i]);
        }
      step *= 100.0; // large enough that J = 0 lies within reach
      e.feasible_step = potential.max_feasible_step(u, step);
      dealii::MultithreadInfo::set_thread_limit(1);
      return e;
    }

  };

  TEST(ThreadedAssembly, SameNumbersOnOneAndTwoThreads)
  {
    if (std::thread::hardware_concurrency() < 2)
      GTEST_SKIP() << "one core: nothing to compare";
    Fixture          f;
    const Evaluation one = f.evaluate_with_threads(1);
    const Evaluation two = f.evaluate_with_threads(2);
    ASSERT_TRUE(one.value.feasible);
    const auto near = [](const double a, const double b, const double scale) {
      EXPECT_NEAR(a, b, 1e-12 * scale);
    };
    near(one.value.value, two.value.value, one.value.magnitude);
    near(one.value.magnitude, two.value.magnitude, one.value.magnitude);
    near(one.value.min_J, two.value.min_J, 1.0);
    for (unsigned int t = 0; t < one.value.term_values.size(); ++t)
      near(one.value.term_values[t], two.value.term_values[t],
           one.value.magnitude);
    const auto max_abs = [](const std::vector<double> &v) {
      double m = 0;
      for (const double x : v)
        m = std::max(m, std::abs(x));
      return m;
    };
    ASSERT_EQ(one.gradient.size(), two.gradient.size());
    for (unsigned int i = 0; i < one.gradient.size(); ++i)
      {
        near(one.gradient[i], two.gradient[i], max_abs(one.gradient));
        near(one.hessian_times_d[i], two.hessian_times_d[i],
             max_abs(one.hessian_times_d));
      }
    near(one.feasible_step, two.feasible_step, one.feasible_step);
    EXPECT_TRUE(std::isfinite(one.feasible_step));
  }

  TEST(LinearSolverChoice, AutoResolvesByProblemSize)
  {
    LinearSolverParameters p;
    p.solver = "auto";
    LinearProblemSize size;
    size.n_dofs = auto_direct_dof_limit(size) - 1;
    EXPECT_EQ(resolve_linear_solver(p, size).solver, "mumps");
    size.n_dofs = auto_direct_dof_limit(size);
    const auto large = resolve_linear_solver(p, size);
    EXPECT_EQ(large.solver, "cg");
    EXPECT_EQ(large.preconditioner, "amg");
    size.degree = 2; // Q2: the p-multigrid (doc/solvers.md)
    EXPECT_EQ(resolve_linear_solver(p, size).preconditioner, "pmg");
    size.degree = 1;
    p.auto_direct_limit = 50000; // the entry overrides the measured limit
    size.n_dofs         = 49999;
    EXPECT_EQ(resolve_linear_solver(p, size).solver, "mumps");
    p.solver = "klu"; // an explicit choice is kept
    EXPECT_EQ(resolve_linear_solver(p, size).solver, "klu");
  }
} // namespace
