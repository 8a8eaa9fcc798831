#include <vbe/energy/global_energy_term.h>

#include <deal.II/base/exceptions.h>
#include <deal.II/lac/trilinos_index_access.h>

#include <Epetra_CrsGraph.h>
#include <Epetra_CrsMatrix.h>

#include <algorithm>
#include <vector>

namespace vbe
{
  namespace
  {
    constexpr auto invalid = dealii::numbers::invalid_dof_index;

    // A block's valid columns as (local column, j), sorted by local
    // column (a repeated column, not in a pair, keeps its order) into
    // @p local_columns and @p order; false if a column is not local.
    bool
    sorted_local_columns(const GlobalContribution::Block &block,
                         const Epetra_Map                &col_map,
                         std::vector<int>                &local_columns,
                         std::vector<unsigned int>       &order)
    {
      using Index = dealii::TrilinosWrappers::types::int_type;
      std::vector<std::pair<int, unsigned int>> sorted;
      bool                                      local = true;
      for (unsigned int j = 0; j < block.columns.size(); ++j)
        if (block.columns[j] != invalid)
          {
            const int local_column =
              col_map.LID(static_cast<Index>(block.columns[j]));
            local = local && local_column >= 0;
            sorted.emplace_back(local_column, j);
          }
      std::sort(sorted.begin(), sorted.end());
      local_columns.resize(sorted.size());
      order.resize(sorted.size());
      for (unsigned int k = 0; k < sorted.size(); ++k)
        {
          local_columns[k] = sorted[k].first;
          order[k]         = sorted[k].second;
        }
      return local;
    }
  } // namespace

  // The blocks' owned rows go into the Epetra rows by local index (as
  // deal.II's add does after looking up the row and every column's global
  // index): each block's columns looked up once and passed in increasing
  // local order (the order the row's entries are stored in). Every entry
  // of a row gets at most one addition per block row, so the additions
  // into each entry come in the same order (the blocks', then their rows')
  // and give the same sums. A row or column this rank does not hold takes
  // deal.II's add (its unsorted global columns).
  void
  add_contribution(const GlobalContribution &c,
                   VectorType               *gradient,
                   MatrixType               *hessian)
  {
    if (gradient != nullptr)
      for (const auto &[dof, value] : c.gradient)
        (*gradient)(dof) += value;
    if (hessian == nullptr)
      return;
    using Index = dealii::TrilinosWrappers::types::int_type;
    // Only the values are written, never the graph (deal.II's own add
    // writes them through the same Epetra matrix).
    auto &m = const_cast<Epetra_CrsMatrix &>(hessian->trilinos_matrix());
    const auto &row_map = m.RowMap();
    const auto &col_map = m.ColMap();
    bool        added   = false;
    std::vector<int>                             local_columns;
    std::vector<unsigned int>                    order;
    std::vector<dealii::types::global_dof_index> columns;
    std::vector<double>                          values;
    for (const auto &block : c.hessian)
      {
        bool columns_found = false, columns_local = true;
        for (unsigned int i = 0; i < block.rows.size(); ++i)
          {
            const auto row = block.rows[i];
            if (row == invalid)
              continue;
            if (!added)
              {
                // What deal.II's add does first (a zero is not added):
                // the matrix's last action is an addition, for compress().
                hessian->add(row, row, 0.0);
                added = true;
              }
            if (!columns_found)
              {
                columns_local = sorted_local_columns(block, col_map,
                                                     local_columns, order);
                columns_found = true;
              }
            const int local_row = row_map.LID(static_cast<Index>(row));
            if (local_row >= 0 && columns_local)
              {
                if (order.empty())
                  continue;
                values.resize(order.size());
                for (unsigned int k = 0; k < order.size(); ++k)
                  values[k] = block.values(i, order[k]);
                const int ierr = m.Epetra_CrsMatrix::SumIntoMyValues(
                  local_row, order.size(), values.data(),
                  local_columns.data());
                AssertThrow(ierr == 0,
                            dealii::TrilinosWrappers::SparseMatrix::
                              ExcTrilinosError(ierr));
              }
            else
              {
                columns.clear();
                values.clear();
                for (unsigned int j = 0; j < block.columns.size(); ++j)
                  if (block.columns[j] != invalid)
                    {
                      columns.push_back(block.columns[j]);
                      values.push_back(block.values(i, j));
                    }
                hessian->add(row, columns.size(), columns.data(),
                             values.data(), false, false);
              }
          }
      }
  }

  bool
  pattern_holds(const GlobalContribution &c, const MatrixType &hessian)
  {
    using Index                   = dealii::TrilinosWrappers::types::int_type;
    const Epetra_CrsMatrix &m     = hessian.trilinos_matrix();
    const Epetra_CrsGraph  &graph = m.Graph();
    const auto             &row_map = m.RowMap();
    const auto             &col_map = m.ColMap();
    // A filled graph's rows are sorted (Epetra_CrsGraph's FillComplete
    // "sorts column-indices within each row"; its Sorted() is protected):
    // searched in place, each block's local columns looked up once.
    // Otherwise each row is copied and sorted.
    const bool       sorted = graph.Filled() && graph.IndicesAreLocal();
    std::vector<int> local_columns, row_copy;
    for (const auto &block : c.hessian)
      {
        bool columns_found = false;
        for (const auto row : block.rows)
          {
            if (row == invalid)
              continue;
            const int local_row = row_map.LID(static_cast<Index>(row));
            if (local_row < 0)
              return false;
            if (!columns_found)
              {
                local_columns.clear();
                for (const auto column : block.columns)
                  if (column != invalid)
                    {
                      const int local_column =
                        col_map.LID(static_cast<Index>(column));
                      if (local_column < 0)
                        return false;
                      local_columns.push_back(local_column);
                    }
                columns_found = true;
              }
            int  n       = 0;
            int *indices = nullptr;
            graph.ExtractMyRowView(local_row, n, indices);
            const int *first = indices, *last = indices + n;
            Assert(!sorted || std::is_sorted(first, last),
                   dealii::ExcInternalError());
            if (!sorted)
              {
                row_copy.assign(indices, indices + n);
                std::sort(row_copy.begin(), row_copy.end());
                first = row_copy.data();
                last  = row_copy.data() + n;
              }
            for (const int local_column : local_columns)
              if (!std::binary_search(first, last, local_column))
                return false;
          }
      }
    return true;
  }
} // namespace vbe
