#pragma once

#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/mapping.h>
#include <deal.II/lac/trilinos_vector.h>

#include <vector>

namespace vbe
{
  /**
   * Translations and infinitesimal rotations of each body of the mesh
   * (connected_bodies.h), about the centre of that body's bounding box and
   * zero on the other bodies, as owned vectors of @p dof_handler (an
   * FE_Q^dim or FE_SimplexP^dim system): the near-null space of elasticity
   * for AMG. Body b holds modes b (dim + r) .. (b + 1)(dim + r) - 1, with
   * r = 1 rotation in 2D and 3 in 3D: dim translations, then the
   * rotations. One body gives the modes about the centre of the whole
   * mesh. The bodies and their centres depend on the mesh alone, so every
   * level of a multigrid has the same ones and the modes of one level
   * interpolate those of the next.
   */
  template <int dim>
  std::vector<dealii::TrilinosWrappers::MPI::Vector>
  make_rigid_body_modes(const dealii::Mapping<dim>    &mapping,
                        const dealii::DoFHandler<dim> &dof_handler);
} // namespace vbe
