#pragma once

#include <deal.II/base/mpi.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/lac/affine_constraints.h>

#include <map>
#include <vector>

namespace vbe
{
  /**
   * The zero boundary values of a coarse level on the same mesh, read off
   * the fine constraints: a boundary face whose fine dofs of a component
   * are all constrained, not all by hanging nodes, is clamped in that
   * component, and so are the coarse dofs of that face and component.
   * @p fine and @p coarse are on one mesh, their cells in the same order.
   */
  template <int dim>
  void
  add_clamped_faces(const dealii::DoFHandler<dim>           &fine,
                    const dealii::AffineConstraints<double> &fine_constraints,
                    const dealii::DoFHandler<dim>           &coarse,
                    dealii::AffineConstraints<double>       &constraints);

  /**
   * The boundary ids whose faces @p constraints clamp, with the clamped
   * components: a component counts where every boundary face of that id
   * (on every rank) has all its dofs of the component constrained. The
   * rule by which a coarser mesh of the hierarchy, whose faces carry the
   * same ids, is clamped too. Collective.
   */
  template <int dim>
  std::map<dealii::types::boundary_id, std::vector<bool>>
  clamped_boundary_components(const dealii::DoFHandler<dim>           &dofs,
                              const dealii::AffineConstraints<double> &constraints,
                              MPI_Comm                                 comm);
} // namespace vbe
