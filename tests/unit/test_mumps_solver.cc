// MumpsSolver hands MUMPS only the upper triangle of a symmetric matrix,
// keeps the analysis across factorizations of one matrix object and
// reports the inertia. Checked on the 1D Laplacian tridiag(-1, 2, -1) of
// size n shifted by s, whose eigenvalues 2 - 2 cos(k pi / (n + 1)) - s are
// known, so the number of negative pivots (Sylvester's law of inertia:
// those of D in LDL^T) is exact. A triangle given twice (off-diagonals
// doubled) or a stale value would leave a residual of order one; a
// correct LDL^T leaves round-off: |b - A x| <= 1e-10 |b| for a condition
// number ~ 1e3. The same test runs on two ranks (ctest
// unit_mumps_solver_np2), rows split between them.

#include <vbe/solvers/linear/mumps_solver.h>

#include <deal.II/base/index_set.h>
#include <deal.II/base/mpi.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>

#include <gtest/gtest.h>

#include <cmath>

namespace
{
  using namespace vbe;

  constexpr unsigned int n = 200;

  struct ShiftedLaplacian
  {
    dealii::IndexSet owned{n};
    MatrixType       matrix;

    ShiftedLaplacian()
    {
      const unsigned int ranks = dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD);
      const unsigned int rank  = dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD);
      owned.add_range(rank * n / ranks, (rank + 1) * n / ranks);
      dealii::DynamicSparsityPattern pattern(n, n, owned);
      for (const auto i : owned)
        for (unsigned int j = (i > 0 ? i - 1 : 0); j <= std::min(i + 1, n - 1); ++j)
          pattern.add(i, j);
      matrix.reinit(owned, owned, pattern, MPI_COMM_WORLD);
    }

    void
    set_shift(const double shift)
    {
      for (const auto i : owned)
        {
          matrix.set(i, i, 2.0 - shift);
          if (i > 0)
            matrix.set(i, i - 1, -1.0);
          if (i + 1 < n)
            matrix.set(i, i + 1, -1.0);
        }
      matrix.compress(dealii::VectorOperation::insert);
    }

    static int
    negative_eigenvalues(const double shift)
    {
      int count = 0;
      for (unsigned int k = 1; k <= n; ++k)
        count += 2.0 - 2.0 * std::cos(k * M_PI / (n + 1)) - shift < 0;
      return count;
    }

    /** |b - A x| / |b| for b_i = sin(i). */
    double
    relative_residual(MumpsSolver &solver)
    {
      VectorType b(owned, MPI_COMM_WORLD), x(owned, MPI_COMM_WORLD),
        r(owned, MPI_COMM_WORLD);
      for (const auto i : owned)
        b[i] = std::sin(1.0 + i);
      b.compress(dealii::VectorOperation::insert);
      std::string message;
      EXPECT_TRUE(solver.solve(x, b, message)) << message;
      matrix.vmult(r, x);
      r -= b;
      return r.l2_norm() / b.l2_norm();
    }
  };

  TEST(MumpsSolver, IndefiniteShiftedLaplacianSolvedWithItsInertia)
  {
    ShiftedLaplacian problem;
    MumpsSolver      solver(SymmetricMatrixKind::indefinite);
    // Three shifts on one analysis: definite, then 3 and 20 negative modes.
    for (const double shift : {0.0, 0.003, 0.1})
      {
        problem.set_shift(shift);
        const auto report = solver.factorize(problem.matrix);
        ASSERT_TRUE(report.success) << report.message;
        // vbe's METIS nested dissection, not a fallback inside MUMPS.
        EXPECT_EQ(report.ordering, "METIS (given)");
        EXPECT_EQ(report.negative_pivots,
                  ShiftedLaplacian::negative_eigenvalues(shift))
          << "shift " << shift;
        EXPECT_LT(problem.relative_residual(solver), 1e-10) << "shift " << shift;
      }
    EXPECT_GT(ShiftedLaplacian::negative_eigenvalues(0.1), 10);
  }

  TEST(MumpsSolver, PositiveDefiniteModeSolves)
  {
    ShiftedLaplacian problem;
    problem.set_shift(-0.5);
    MumpsSolver solver(SymmetricMatrixKind::positive_definite);
    const auto  report = solver.factorize(problem.matrix);
    ASSERT_TRUE(report.success) << report.message;
    EXPECT_EQ(report.negative_pivots, 0);
    EXPECT_LT(problem.relative_residual(solver), 1e-12);
  }

  TEST(MumpsSolver, SingularMatrixIsReported)
  {
    // Free ends (diagonal 1 in the first and last row): every row sums to
    // zero, so the constant vector is a null vector; and the zero matrix.
    for (const bool zero : {false, true})
      {
        ShiftedLaplacian problem;
        problem.set_shift(0.0);
        for (const auto i : problem.owned)
          if (i == 0 || i + 1 == n)
            problem.matrix.set(i, i, 1.0);
        problem.matrix.compress(dealii::VectorOperation::insert);
        if (zero)
          problem.matrix = 0;
        MumpsSolver solver(SymmetricMatrixKind::indefinite);
        const auto  report = solver.factorize(problem.matrix);
        EXPECT_FALSE(report.success) << "zero matrix: " << zero;
        EXPECT_NE(report.message.find("singular"), std::string::npos)
          << report.message;
      }
  }
} // namespace
