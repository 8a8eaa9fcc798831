#pragma once

#include <vbe/fem/discretization.h>

#include <Epetra_Map.h>

#include <memory>
#include <vector>

namespace vbe
{
  /**
   * @brief Local (Epetra) row and column indices of the dofs of each
   * locally owned cell, for a matrix and vector layout, so that cells with
   * no constrained and no off-rank dof add their rows straight into the
   * Trilinos storage (SumIntoMyValues) instead of through global-to-local
   * lookups for every entry. Other cells take deal.II's general path.
   *
   * Built for the maps of one matrix and rebuilt when a matrix with other
   * maps comes (compared element by element, not by address).
   */
  template <int dim>
  class LocalAssemblyIndices
  {
  public:
    /** Makes the indices fit @p matrix and @p vector (no-op if they do). */
    void
    update(const Discretization<dim> &disc,
           const MatrixType          *matrix,
           const VectorType          &vector);

    /**
     * The local rows (also the vector's local entries) and local columns
     * of the dofs of @p cell, or nullptr where the cell needs the general
     * path.
     */
    const int *
    rows(const unsigned int active_cell_index) const;
    const int *
    columns(const unsigned int active_cell_index) const;

  private:
    unsigned int                dofs_per_cell = 0;
    std::unique_ptr<Epetra_Map> row_map, column_map; // what they were built for
    bool                        with_columns = false;
    std::vector<int>            row_index, column_index;
    std::vector<bool>           direct;
  };
} // namespace vbe
