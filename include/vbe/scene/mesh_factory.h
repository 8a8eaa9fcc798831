#pragma once

#include <vbe/scene/scene.h>

#include <deal.II/grid/tria.h>

namespace vbe
{
  /**
   * @brief Fills @p triangulation (empty, possibly distributed) with the
   * scene's coarse mesh, refines it, and checks that every boundary id the
   * scene names and every material id of the mesh exist. Throws InputError.
   */
  template <int dim>
  void
  create_mesh(const Scene &scene, dealii::Triangulation<dim> &triangulation);
} // namespace vbe
