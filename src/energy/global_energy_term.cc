#include <vbe/energy/global_energy_term.h>

#include <deal.II/base/exceptions.h>
#include <deal.II/lac/trilinos_index_access.h>

#include <Epetra_CrsMatrix.h>

#include <algorithm>
#include <unordered_map>
#include <vector>

namespace vbe
{
  namespace
  {
    constexpr auto invalid = dealii::numbers::invalid_dof_index;
  }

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
    std::vector<dealii::types::global_dof_index> columns;
    std::vector<double>                          values;
    for (const auto &block : c.hessian)
      for (unsigned int i = 0; i < block.rows.size(); ++i)
        {
          if (block.rows[i] == invalid)
            continue;
          columns.clear();
          values.clear();
          for (unsigned int j = 0; j < block.columns.size(); ++j)
            if (block.columns[j] != invalid)
              {
                columns.push_back(block.columns[j]);
                values.push_back(block.values(i, j));
              }
          hessian->add(block.rows[i], columns.size(), columns.data(),
                       values.data(), false, true);
        }
  }

  bool
  pattern_holds(const GlobalContribution &c, const MatrixType &hessian)
  {
    using Index             = dealii::TrilinosWrappers::types::int_type;
    const Epetra_CrsMatrix &m       = hessian.trilinos_matrix();
    const auto             &row_map = m.RowMap();
    const auto             &col_map = m.ColMap();
    // Each row's local columns, sorted once per call (Epetra does not
    // promise sorted rows).
    std::unordered_map<int, std::vector<int>> sorted_rows;
    const auto columns_of = [&](const int local_row) -> const std::vector<int> & {
      auto [it, inserted] = sorted_rows.try_emplace(local_row);
      if (inserted)
        {
          int  n       = 0;
          int *indices = nullptr;
          m.Graph().ExtractMyRowView(local_row, n, indices);
          it->second.assign(indices, indices + n);
          std::sort(it->second.begin(), it->second.end());
        }
      return it->second;
    };
    for (const auto &block : c.hessian)
      for (const auto row : block.rows)
        {
          if (row == invalid)
            continue;
          const int local_row = row_map.LID(static_cast<Index>(row));
          if (local_row < 0)
            return false;
          const auto &present = columns_of(local_row);
          for (const auto column : block.columns)
            {
              if (column == invalid)
                continue;
              const int local_column = col_map.LID(static_cast<Index>(column));
              if (local_column < 0 ||
                  !std::binary_search(present.begin(), present.end(),
                                      local_column))
                return false;
            }
        }
    return true;
  }
} // namespace vbe
