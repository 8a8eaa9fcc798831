#pragma once

#include <vbe/fem/discretization.h>

#include <Epetra_Map.h>

#include <cstdint>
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
   * maps comes (compared element by element, not by address). It also
   * holds where each cell's dofs sit in a ghosted vector, so that cell
   * values are read without a global-to-local lookup per dof.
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

    /**
     * Where the entries of @p cell's matrix sit in the rows of the CSR
     * storage of the last update()'s matrix: entry (i, j) of the cell
     * matrix at offset [i * dofs_per_cell + j] from the start of local row
     * rows()[i], or nullptr (no matrix, a row longer than 256 entries, or a
     * cell of the general path). A caller checks the column index at each
     * position before adding, so a matrix of another pattern with the same
     * storage is caught, not corrupted.
     */
    const std::uint8_t *
    positions(const unsigned int active_cell_index) const;

    /** Makes ghosted() fit the layout of @p ghosted_vector (no-op if it does). */
    void
    update_ghosted(const Discretization<dim> &disc, const VectorType &ghosted_vector);

    /**
     * The local entries of the dofs of @p cell in a ghosted vector of the
     * layout of the last update_ghosted() (nullptr before one), so that a
     * cell's values are read without a global-to-local lookup per dof.
     */
    const int *
    ghosted(const unsigned int active_cell_index) const;

    /** Whether @p vector has the layout ghosted() is for. */
    bool
    fits_ghosted(const VectorType &vector) const;

  private:
    /** Remakes positions() where @p matrix's storage is not the one they
     * were made for. */
    void
    update_positions(const MatrixType &matrix);

    unsigned int                dofs_per_cell = 0;
    std::unique_ptr<Epetra_Map> row_map, column_map; // what they were built for
    bool                        with_columns = false;
    std::vector<int>            row_index, column_index;
    std::vector<bool>           direct;
    // positions(): the CSR storage they were made for, and per cell a flag.
    const int                  *positions_offsets = nullptr;
    const int                  *positions_indices = nullptr;
    int                         positions_nonzeros = -1;
    std::vector<std::uint8_t>   position;
    std::vector<bool>           has_positions;
    std::unique_ptr<Epetra_Map> ghosted_map;
    std::vector<int>            ghosted_index;
  };
} // namespace vbe
