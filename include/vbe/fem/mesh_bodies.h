#pragma once

#include <vbe/fem/discretization_settings.h>

#include <deal.II/grid/manifold.h>
#include <deal.II/grid/tria.h>

#include <memory>
#include <vector>

namespace vbe
{
  /** A manifold of a placed body, under the id it has in the merged mesh. */
  template <int dim>
  struct BodyManifold
  {
    dealii::types::manifold_id             id;
    std::unique_ptr<dealii::Manifold<dim>> manifold;
  };

  /**
   * @brief Rotates and shifts one generated body as @p placement says.
   *
   * Bodies made by one generator share its manifold ids, and the manifolds
   * describe the body where the generator made it. So each manifold id of
   * @p body is renumbered from @p next_id on (which advances), and its
   * manifold is appended to @p manifolds moved with the body (a
   * PlacedManifold; a TransfiniteInterpolationManifold is left to be
   * rebuilt on the merged mesh). With flat() the body's ids are all flat
   * and nothing is appended.
   */
  template <int dim>
  void
  place_body(const MeshParameters::Body       &placement,
             dealii::Triangulation<dim>       &body,
             dealii::types::manifold_id       &next_id,
             std::vector<BodyManifold<dim>>   &manifolds);

  /**
   * @brief Merges the generated bodies of Mesh/Bodies into one coarse mesh.
   *
   * @p bodies are the coarse meshes of settings.mesh.bodies, in that order,
   * each with its material id applied and placed by place_body. @p merged
   * gets all their cells with their material ids, the boundary and
   * manifold ids of every face, edge and cell (copied object by object:
   * deal.II's merge_triangulations drops boundary ids) and @p manifolds. Bodies that share a vertex are joined
   * by the merge, so they are refused: InputError on Mesh/Bodies naming the
   * two bodies (from 1), or the one body whose own vertices coincide.
   */
  template <int dim>
  void
  merge_bodies(const DiscretizationSettings                         &settings,
               const std::vector<const dealii::Triangulation<dim> *> &bodies,
               std::vector<BodyManifold<dim>>                         manifolds,
               dealii::Triangulation<dim>                            &merged);
} // namespace vbe
