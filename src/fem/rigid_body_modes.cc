#include <vbe/fem/connected_bodies.h>
#include <vbe/fem/rigid_body_modes.h>

#include <deal.II/base/mpi.h>
#include <deal.II/dofs/dof_tools.h>

#include <map>

namespace vbe
{
  template <int dim>
  std::vector<dealii::TrilinosWrappers::MPI::Vector>
  make_rigid_body_modes(const dealii::Mapping<dim>    &mapping,
                        const dealii::DoFHandler<dim> &dof_handler)
  {
    const auto &fe = dof_handler.get_fe();
    std::map<dealii::types::global_dof_index, dealii::Point<dim>> points;
    dealii::DoFTools::map_dofs_to_support_points(mapping, dof_handler, points);
    std::map<dealii::types::global_dof_index, unsigned int> component_of;
    std::vector<dealii::types::global_dof_index> indices(fe.n_dofs_per_cell());
    for (const auto &cell : dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          cell->get_dof_indices(indices);
          for (unsigned int i = 0; i < indices.size(); ++i)
            component_of[indices[i]] = fe.system_to_component_index(i).first;
        }
    // Bodies that share no dof move rigidly each on its own: every body
    // gets its own modes, about its own centre, zero on the other bodies.
    const ConnectedBodies<dim>      bodies = find_connected_bodies(dof_handler);
    std::vector<dealii::Point<dim>> centres;
    for (const auto &box : bodies.bounding_boxes)
      centres.push_back(box.center());

    const MPI_Comm comm = dof_handler.get_triangulation().get_communicator();
    const dealii::IndexSet &owned         = dof_handler.locally_owned_dofs();
    const unsigned int      n_rotations   = dim == 2 ? 1 : 3;
    const unsigned int      modes_of_body = dim + n_rotations;
    std::vector<dealii::TrilinosWrappers::MPI::Vector> modes(bodies.n_bodies *
                                                             modes_of_body);
    for (auto &m : modes)
      m.reinit(owned, comm);
    for (const auto &[dof, point] : points)
      {
        if (!owned.is_element(dof))
          continue;
        const auto found = component_of.find(dof);
        if (found == component_of.end())
          continue;
        const unsigned int body = bodies.body_of(dof);
        auto *const        mode = &modes[body * modes_of_body];
        const unsigned int c    = found->second;
        const auto         X    = point - centres[body];
        mode[c][dof]            = 1.0;
        if (dim == 2)
          mode[2][dof] = c == 0 ? -X[1] : X[0];
        else
          {
            // X x e_r: the unit rotation about axis r (the sign is the
            // former code's, kept so that one body's answers keep their bits).
            const unsigned int a = (c + 1) % 3, b = (c + 2) % 3;
            mode[dim + a][dof] = -X[b];
            mode[dim + b][dof] = X[a];
          }
      }
    for (auto &m : modes)
      m.compress(dealii::VectorOperation::insert);
    return modes;
  }

  template std::vector<dealii::TrilinosWrappers::MPI::Vector>
  make_rigid_body_modes(const dealii::Mapping<2> &,
                        const dealii::DoFHandler<2> &);
  template std::vector<dealii::TrilinosWrappers::MPI::Vector>
  make_rigid_body_modes(const dealii::Mapping<3> &,
                        const dealii::DoFHandler<3> &);
} // namespace vbe
