#include <vbe/solvers/linear/smallest_eigenpairs.h>

#include <AnasaziBasicEigenproblem.hpp>
#include <AnasaziEpetraAdapter.hpp>
#include <AnasaziLOBPCGSolMgr.hpp>
#include <deal.II/base/mpi.h>

#include <Epetra_Map.h>
#include <Epetra_MultiVector.h>
#include <Epetra_Operator.h>
#include <Teuchos_ParameterList.hpp>
#include <Teuchos_RCP.hpp>

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <stdexcept>

namespace vbe
{
  namespace
  {
    /**
     * An Epetra operator whose Apply() is a preconditioner function on
     * deal.II vectors of the matrix's map: LOBPCG applies its
     * preconditioner T by Apply().
     */
    class FunctionOperator : public Epetra_Operator
    {
    public:
      FunctionOperator(const MatrixType &matrix,
                       const PreconditionerFunction &function)
        : matrix(matrix)
        , function(function)
      {
        in.reinit(matrix.locally_owned_domain_indices(),
                  matrix.get_mpi_communicator());
        out.reinit(in);
      }

      int
      Apply(const Epetra_MultiVector &X, Epetra_MultiVector &Y) const override
      {
        const int n = X.MyLength();
        for (int j = 0; j < X.NumVectors(); ++j)
          {
            std::copy(X[j], X[j] + n, in.begin());
            function(out, in);
            std::copy(out.begin(), out.begin() + n, Y[j]);
          }
        return 0;
      }

      int
      ApplyInverse(const Epetra_MultiVector &, Epetra_MultiVector &) const
        override
      {
        return -1;
      }
      int
      SetUseTranspose(bool) override
      {
        return -1; // symmetric: never asked for
      }
      double
      NormInf() const override
      {
        return 0.0;
      }
      const char *
      Label() const override
      {
        return "vbe preconditioner";
      }
      bool
      UseTranspose() const override
      {
        return false;
      }
      bool
      HasNormInf() const override
      {
        return false;
      }
      const Epetra_Comm &
      Comm() const override
      {
        return matrix.trilinos_matrix().Comm();
      }
      const Epetra_Map &
      OperatorDomainMap() const override
      {
        return matrix.trilinos_matrix().DomainMap();
      }
      const Epetra_Map &
      OperatorRangeMap() const override
      {
        return matrix.trilinos_matrix().RangeMap();
      }

    private:
      const MatrixType             &matrix;
      const PreconditionerFunction &function;
      mutable VectorType            in, out;
    };

    /** A value in [-0.5, 0.5) from a global index and a column: the same
     * on any number of ranks. */
    double
    hashed_unit(const std::uint64_t index, const std::uint64_t column)
    {
      std::uint64_t h = index * 0x9E3779B97F4A7C15ULL + column * 0xBF58476D1CE4E5B9ULL;
      h ^= h >> 31;
      h *= 0x94D049BB133111EBULL;
      h ^= h >> 29;
      return static_cast<double>(h >> 11) / 9007199254740992.0 - 0.5;
    }

    /** The converged pairs of @p solution into @p report, ascending, each
     * vector's sign fixed: r.v >= 0 for a fixed pseudo-random r (from the
     * global indices), so that every solver and rank count hands on the
     * same vector. */
    void
    collect_pairs(const Anasazi::Eigensolution<double, Epetra_MultiVector> &solution,
                  const MatrixType &A,
                  EigenpairsReport &report)
    {
      const Epetra_Map &map = A.trilinos_matrix().DomainMap();
      std::vector<int>  order(solution.numVecs);
      std::iota(order.begin(), order.end(), 0);
      std::sort(order.begin(), order.end(), [&](const int x, const int y) {
        return solution.Evals[x].realpart < solution.Evals[y].realpart;
      });
      for (const int k : order)
        {
          report.values.push_back(solution.Evals[k].realpart);
          VectorType v;
          v.reinit(A.locally_owned_domain_indices(), A.get_mpi_communicator());
          const double *column = (*solution.Evecs)[k];
          std::copy(column, column + map.NumMyElements(), v.begin());
          double local = 0;
          for (int i = 0; i < map.NumMyElements(); ++i)
            local += hashed_unit(map.GID64(i), 7919) * column[i];
          if (dealii::Utilities::MPI::sum(local, A.get_mpi_communicator()) < 0)
            v *= -1.0;
          report.vectors.push_back(std::move(v));
        }
    }
  } // namespace

  EigenpairsReport
  smallest_eigenpairs(const MatrixType             &A,
                      const MatrixType             &B,
                      const PreconditionerFunction &preconditioner,
                      const unsigned int            n,
                      const double                  tolerance,
                      const unsigned int            max_iterations,
                      const std::vector<VectorType> &start_vectors)
  {
    using MV = Epetra_MultiVector;
    using OP = Epetra_Operator;
    EigenpairsReport report;
    const Epetra_Map &map   = A.trilinos_matrix().DomainMap();
    const int         block = static_cast<int>(n);
    auto start = Teuchos::rcp(new MV(map, block));
    for (int j = 0; j < block; ++j)
      for (int i = 0; i < map.NumMyElements(); ++i)
        (*start)[j][i] = hashed_unit(map.GID64(i), j);
    for (int j = 0; j < std::min<int>(block, start_vectors.size()); ++j)
      std::copy(start_vectors[j].begin(),
                start_vectors[j].begin() + map.NumMyElements(), (*start)[j]);

    Teuchos::RCP<const OP> a = Teuchos::rcpFromRef(
      static_cast<const OP &>(A.trilinos_matrix()));
    Teuchos::RCP<const OP> b = Teuchos::rcpFromRef(
      static_cast<const OP &>(B.trilinos_matrix()));
    auto problem =
      Teuchos::rcp(new Anasazi::BasicEigenproblem<double, MV, OP>(a, b, start));
    problem->setHermitian(true);
    problem->setNEV(block);
    problem->setPrec(Teuchos::rcp(new FunctionOperator(A, preconditioner)));
    if (!problem->setProblem())
      {
        report.message = "Anasazi refused the eigenproblem";
        return report;
      }
    Teuchos::ParameterList settings;
    settings.set("Which", std::string("SR"));
    settings.set("Block Size", block);
    settings.set("Maximum Iterations", static_cast<int>(max_iterations));
    settings.set("Convergence Tolerance", tolerance);
    settings.set("Relative Convergence Tolerance", true);
    settings.set("Use Locking", true);
    settings.set("Full Ortho", true);
    settings.set("Verbosity", static_cast<int>(Anasazi::Errors));
    try
      {
        Anasazi::LOBPCGSolMgr<double, MV, OP> manager(problem, settings);
        report.converged  = manager.solve() == Anasazi::Converged;
        report.iterations = manager.getNumIters();
      }
    catch (const std::exception &e)
      {
        report.message = std::string("LOBPCG failed: ") + e.what();
        return report;
      }
    collect_pairs(problem->getSolution(), A, report);
    if (!report.converged)
      report.message = "LOBPCG did not converge in " +
                       std::to_string(max_iterations) + " iterations";
    return report;
  }
} // namespace vbe
