#include <vbe/energy/local_assembly_indices.h>

#include <Epetra_CrsMatrix.h>
#include <Epetra_FEVector.h>

#include <algorithm>

namespace vbe
{
  namespace
  {
    bool
    same_map(const std::unique_ptr<Epetra_Map> &cached, const Epetra_BlockMap &map)
    {
      return cached && cached->SameAs(map);
    }
  } // namespace

  template <int dim>
  void
  LocalAssemblyIndices<dim>::update(const Discretization<dim> &disc,
                                    const MatrixType          *matrix,
                                    const VectorType          &vector)
  {
    const Epetra_BlockMap &vector_map = vector.trilinos_vector().Map();
    if (matrix != nullptr)
      {
        const Epetra_CrsMatrix &A = matrix->trilinos_matrix();
        // The vector's entries are addressed with the matrix's row indices.
        if (with_columns && same_map(row_map, A.RowMap()) &&
            same_map(column_map, A.ColMap()) && A.RowMap().SameAs(vector_map))
          {
            update_positions(*matrix);
            return;
          }
      }
    else if (same_map(row_map, vector_map))
      return;

    positions_offsets = nullptr;
    position.clear();
    has_positions.clear();
    dofs_per_cell = disc.fe.n_dofs_per_cell();
    const unsigned int n_cells =
      disc.dof_handler.get_triangulation().n_active_cells();
    row_index.assign(n_cells * dofs_per_cell, -1);
    column_index.assign(matrix != nullptr ? n_cells * dofs_per_cell : 0, -1);
    direct.assign(n_cells, false);
    with_columns = matrix != nullptr;
    const Epetra_BlockMap &rows_of =
      matrix != nullptr ? matrix->trilinos_matrix().RowMap() : vector_map;
    const bool usable = !with_columns || rows_of.SameAs(vector_map);
    row_map = std::make_unique<Epetra_Map>(
      static_cast<const Epetra_Map &>(rows_of));
    column_map =
      with_columns ? std::make_unique<Epetra_Map>(matrix->trilinos_matrix().ColMap()) :
                     nullptr;
    if (!usable)
      return;

    std::vector<dealii::types::global_dof_index> dofs(dofs_per_cell);
    for (const auto &cell : disc.dof_handler.active_cell_iterators())
      {
        if (!cell->is_locally_owned())
          continue;
        cell->get_dof_indices(dofs);
        const unsigned int offset = cell->active_cell_index() * dofs_per_cell;
        bool               ok     = true;
        for (unsigned int i = 0; i < dofs_per_cell && ok; ++i)
          {
            const int gid = static_cast<int>(dofs[i]);
            row_index[offset + i] = rows_of.LID(gid);
            if (with_columns)
              column_index[offset + i] = column_map->LID(gid);
            ok = row_index[offset + i] >= 0 &&
                 (!with_columns || column_index[offset + i] >= 0) &&
                 !disc.homogeneous_constraints.is_constrained(dofs[i]);
          }
        direct[cell->active_cell_index()] = ok;
      }
    if (matrix != nullptr)
      update_positions(*matrix);
  }

  template <int dim>
  void
  LocalAssemblyIndices<dim>::update_positions(const MatrixType &matrix)
  {
    const Epetra_CrsMatrix &A       = matrix.trilinos_matrix();
    int                    *offsets = nullptr, *indices = nullptr;
    double                 *values  = nullptr;
    if (A.ExtractCrsDataPointers(offsets, indices, values) != 0)
      {
        position.clear();
        has_positions.clear();
        positions_offsets = nullptr;
        return;
      }
    if (offsets == positions_offsets && indices == positions_indices &&
        A.NumMyNonzeros() == positions_nonzeros)
      return;
    positions_offsets  = offsets;
    positions_indices  = indices;
    positions_nonzeros = A.NumMyNonzeros();
    position.clear();
    has_positions.assign(direct.size(), false);
    int               longest_row = 0;
    std::vector<bool> sorted(A.NumMyRows());
    for (int r = 0; r < A.NumMyRows(); ++r)
      {
        longest_row = std::max(longest_row, offsets[r + 1] - offsets[r]);
        sorted[r] = std::is_sorted(indices + offsets[r], indices + offsets[r + 1]);
      }
    // One byte per entry (192 bytes per dof at Q1): rows of Q2 hexahedra
    // (375 entries) do without.
    if (longest_row > 256)
      return;
    const unsigned int n = dofs_per_cell;
    position.assign(direct.size() * n * n, 0);
    // The cell's columns in ascending order: one merge along each sorted row.
    std::vector<std::pair<int, unsigned int>> by_column(n);
    for (unsigned int c = 0; c < direct.size(); ++c)
      {
        if (!direct[c])
          continue;
        for (unsigned int j = 0; j < n; ++j)
          by_column[j] = {column_index[c * n + j], j};
        std::sort(by_column.begin(), by_column.end());
        bool          found = true;
        std::uint8_t *cell  = &position[std::size_t(c) * n * n];
        for (unsigned int i = 0; i < n && found; ++i)
          {
            const int  row   = row_index[c * n + i];
            const int *begin = indices + offsets[row];
            const int *end   = indices + offsets[row + 1];
            const int *at    = begin;
            for (const auto &[column, j] : by_column)
              {
                if (sorted[row])
                  while (at != end && *at < column)
                    ++at;
                else
                  at = std::find(begin, end, column);
                found = at != end && *at == column;
                if (!found)
                  break;
                cell[i * n + j] = static_cast<std::uint8_t>(at - begin);
              }
          }
        has_positions[c] = found;
      }
  }

  template <int dim>
  const std::uint8_t *
  LocalAssemblyIndices<dim>::positions(const unsigned int active_cell_index) const
  {
    return active_cell_index < has_positions.size() &&
               has_positions[active_cell_index] ?
             &position[std::size_t(active_cell_index) * dofs_per_cell * dofs_per_cell] :
             nullptr;
  }

  template <int dim>
  const int *
  LocalAssemblyIndices<dim>::rows(const unsigned int active_cell_index) const
  {
    return active_cell_index < direct.size() && direct[active_cell_index] ?
             &row_index[active_cell_index * dofs_per_cell] :
             nullptr;
  }

  template <int dim>
  const int *
  LocalAssemblyIndices<dim>::columns(const unsigned int active_cell_index) const
  {
    return with_columns && active_cell_index < direct.size() &&
               direct[active_cell_index] ?
             &column_index[active_cell_index * dofs_per_cell] :
             nullptr;
  }

  template <int dim>
  void
  LocalAssemblyIndices<dim>::update_ghosted(const Discretization<dim> &disc,
                                            const VectorType &ghosted_vector)
  {
    if (fits_ghosted(ghosted_vector))
      return;
    const Epetra_BlockMap &map = ghosted_vector.trilinos_vector().Map();
    dofs_per_cell              = disc.fe.n_dofs_per_cell();
    const unsigned int     n   = dofs_per_cell;
    ghosted_map = std::make_unique<Epetra_Map>(static_cast<const Epetra_Map &>(map));
    ghosted_index.assign(disc.dof_handler.get_triangulation().n_active_cells() * n, -1);
    std::vector<dealii::types::global_dof_index> dofs(n);
    for (const auto &cell : disc.dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          cell->get_dof_indices(dofs);
          int *local = &ghosted_index[cell->active_cell_index() * n];
          for (unsigned int i = 0; i < n; ++i)
            {
              local[i] = map.LID(static_cast<int>(dofs[i]));
              // A ghosted vector holds every dof of an owned cell.
              AssertThrow(local[i] >= 0, dealii::ExcInternalError());
            }
        }
  }

  template <int dim>
  bool
  LocalAssemblyIndices<dim>::fits_ghosted(const VectorType &vector) const
  {
    return same_map(ghosted_map, vector.trilinos_vector().Map());
  }

  template <int dim>
  const int *
  LocalAssemblyIndices<dim>::ghosted(const unsigned int active_cell_index) const
  {
    const std::size_t n = dofs_per_cell;
    return ghosted_map && (active_cell_index + 1) * n <= ghosted_index.size() ?
             &ghosted_index[active_cell_index * n] :
             nullptr;
  }

  template class LocalAssemblyIndices<2>;
  template class LocalAssemblyIndices<3>;
} // namespace vbe
