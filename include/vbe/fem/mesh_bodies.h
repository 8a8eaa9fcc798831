#pragma once

#include <vbe/fem/discretization_settings.h>

#include <deal.II/grid/tria.h>

#include <vector>

namespace vbe
{
  /**
   * @brief Merges the generated bodies of Mesh/Bodies into one coarse mesh.
   *
   * @p bodies are the coarse meshes of settings.mesh.bodies, in that order,
   * each with its material id and shift applied. @p merged gets all their
   * cells with their material ids and the boundary id of every boundary
   * face (deal.II's merge_triangulations drops those; they are copied here
   * face by face), and no manifolds. Bodies that share a vertex are joined
   * by the merge, so they are refused: InputError on Mesh/Bodies naming the
   * two bodies (from 1), or the one body whose own vertices coincide.
   */
  template <int dim>
  void
  merge_bodies(const DiscretizationSettings                         &settings,
               const std::vector<const dealii::Triangulation<dim> *> &bodies,
               dealii::Triangulation<dim>                            &merged);
} // namespace vbe
