#pragma once

#include <deal.II/base/bounding_box.h>
#include <deal.II/base/index_set.h>
#include <deal.II/dofs/dof_handler.h>

#include <vector>

namespace vbe
{
  /**
   * @brief The bodies of a mesh: its connected components, two cells being
   * joined when they share a dof.
   *
   * Bodies are numbered 0 .. n_bodies - 1 in the order of their first
   * coarse cell in the mesh as generated or read (the order of
   * Mesh/Bodies, of a gmsh file's elements). That order depends on the
   * mesh alone, not on the partition or the finite element, so it is the
   * same on any number of ranks and on every level of a p-multigrid.
   */
  template <int dim> struct ConnectedBodies
  {
    unsigned int n_bodies = 0;
    /** The locally owned dofs, in the order of body_of_owned_dof. */
    dealii::IndexSet owned_dofs;
    /** Body of each locally owned dof (the n-th owned dof at n). */
    std::vector<unsigned int> body_of_owned_dof;
    /**
     * Bounding box of the vertices of each body's cells, the same on every
     * rank: with one body, the box of the whole mesh.
     */
    std::vector<dealii::BoundingBox<dim>> bounding_boxes;

    /** Body of the locally owned @p dof. */
    unsigned int
    body_of(const dealii::types::global_dof_index dof) const
    {
      return body_of_owned_dof[owned_dofs.index_within_set(dof)];
    }
  };

  /**
   * The bodies of the mesh of @p dof_handler, found by label propagation:
   * each rank joins its locally relevant dofs through its owned and ghost
   * cells (union-find), every dof takes the smallest label of its local
   * component (a cell's label: its coarse cell's place in the input mesh)
   * and of the ghost copies the component holds, and the ranks
   * exchange ghosts until no label changes. Works on p4est and fully
   * distributed meshes (no replicated coarse mesh needed). Collective.
   */
  template <int dim>
  ConnectedBodies<dim>
  find_connected_bodies(const dealii::DoFHandler<dim> &dof_handler);
} // namespace vbe
