#pragma once

#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/mapping.h>
#include <deal.II/lac/trilinos_vector.h>

#include <vector>

namespace vbe
{
  /**
   * Translations and infinitesimal rotations about the centre of the
   * body's bounding box, as owned vectors of @p dof_handler (an FE_Q^dim
   * system): the near-null space of elasticity for AMG. Every level of a
   * multigrid uses the same centre, so the modes of one level interpolate
   * those of the next.
   */
  template <int dim>
  std::vector<dealii::TrilinosWrappers::MPI::Vector>
  make_rigid_body_modes(const dealii::Mapping<dim>    &mapping,
                        const dealii::DoFHandler<dim> &dof_handler);
} // namespace vbe
