#pragma once

#include <deal.II/grid/tria.h>

namespace vbe
{
  /**
   * @brief Makes every manifold of @p triangulation belong to it.
   *
   * Triangulation::copy_triangulation clones the source's manifolds, and a
   * cloned TransfiniteInterpolationManifold still describes (and later
   * reads) the coarse cells of the triangulation it was made on; once that
   * one is gone, refinement reads freed memory. Each such manifold is
   * rebuilt here on @p triangulation's own coarse cells. Call it after
   * every copy, before the first refinement.
   */
  template <int dim>
  void
  bind_manifolds_to(dealii::Triangulation<dim> &triangulation);

  /** Whether any cell, face or edge of @p triangulation lies on a manifold
   * other than the flat one (its geometry is curved). */
  template <int dim>
  bool
  has_curved_manifolds(const dealii::Triangulation<dim> &triangulation);
} // namespace vbe
