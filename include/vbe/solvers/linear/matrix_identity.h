#pragma once

#include <vbe/fem/discretization.h>

#include <deal.II/base/mpi.h>

#include <Epetra_CrsGraph.h>
#include <Epetra_CrsMatrix.h>

#include <memory>

namespace vbe
{
  /**
   * @brief Whether a matrix is the one a solver prepared for: the same
   * Trilinos object with the same sparsity. A solver that keeps a
   * factorization or a multigrid hierarchy must start over when either
   * changed; the matrix's address alone does not tell, because
   * reinit() with a new pattern (contact couplings) keeps the wrapper and
   * replaces what it holds.
   *
   * It holds a reference to the remembered sparsity graph (Epetra counts
   * references to a graph's data), so that data cannot be freed and its
   * address handed to a new graph while it is remembered.
   */
  class MatrixIdentity
  {
  public:
    /** Whether @p m is the remembered matrix with the remembered sparsity
     * on every rank of its communicator (collective): a rank whose
     * allocator happens to give a new matrix the old one's addresses must
     * not reuse a factorization that the other ranks redo (their
     * collective calls would no longer match). */
    bool
    same(const MatrixType &m) const
    {
      const bool here =
        graph != nullptr && storage == &m.trilinos_matrix() &&
        graph->DataPtr() == m.trilinos_matrix().Graph().DataPtr();
      return dealii::Utilities::MPI::min(here ? 1u : 0u,
                                         m.get_mpi_communicator()) == 1u;
    }

    void
    remember(const MatrixType &m)
    {
      storage = &m.trilinos_matrix();
      graph   = std::make_unique<Epetra_CrsGraph>(m.trilinos_matrix().Graph());
    }

    void
    forget()
    {
      storage = nullptr;
      graph.reset();
    }

  private:
    const Epetra_CrsMatrix          *storage = nullptr;
    std::unique_ptr<Epetra_CrsGraph> graph;
  };
} // namespace vbe
