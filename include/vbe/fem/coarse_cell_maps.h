#pragma once

#include <vbe/fem/curved_coarse_cells.h>

#include <deal.II/fe/fe.h>

#include <map>

namespace vbe
{
  /** The level-0 ancestor of @p cell: the cell whose curved map it
   * inherits. */
  template <typename Cell>
  Cell
  coarse_ancestor(Cell cell)
  {
    while (cell->level() > 0)
      cell = cell->parent();
    return cell;
  }

  /** The curved map of coarse cell @p coarse at its unit point @p xi: its
   * second-order nodes weighted by @p fe's shape functions. */
  template <int dim, typename Cell>
  dealii::Point<dim>
  coarse_map_point(const CurvedCoarseCells<dim>    &curved,
                   const dealii::FiniteElement<dim> &fe,
                   const Cell                       &coarse,
                   const dealii::Point<dim>         &xi)
  {
    const auto        &nodes = curved.support_points[coarse->index()];
    dealii::Point<dim> x;
    for (unsigned int k = 0; k < nodes.size(); ++k)
      x += fe.shape_value(k, xi) * nodes[k];
    return x;
  }

  /** Puts every vertex of @p triangulation that @p moved holds (by vertex
   * index) where it says. */
  template <int dim>
  void
  move_vertices(dealii::Triangulation<dim>                       &triangulation,
                const std::map<unsigned int, dealii::Point<dim>> &moved)
  {
    for (const auto &cell : triangulation.cell_iterators())
      for (const unsigned int v : cell->vertex_indices())
        {
          const auto found = moved.find(cell->vertex_index(v));
          if (found != moved.end())
            cell->vertex(v) = found->second;
        }
  }
} // namespace vbe
