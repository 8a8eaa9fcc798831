#include <vbe/energy/local_assembly_indices.h>

#include <Epetra_CrsMatrix.h>
#include <Epetra_FEVector.h>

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
          return;
      }
    else if (same_map(row_map, vector_map))
      return;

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

  template class LocalAssemblyIndices<2>;
  template class LocalAssemblyIndices<3>;
} // namespace vbe
