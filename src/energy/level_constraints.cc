#include <vbe/energy/level_constraints.h>

#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe.h>

namespace vbe
{
  template <int dim>
  void
  add_clamped_faces(const dealii::DoFHandler<dim>           &fine,
                    const dealii::AffineConstraints<double> &fine_constraints,
                    const dealii::DoFHandler<dim>           &coarse,
                    dealii::AffineConstraints<double>       &constraints)
  {
    const dealii::IndexSet relevant =
      dealii::DoFTools::extract_locally_relevant_dofs(fine);
    dealii::AffineConstraints<double> hanging(relevant);
    dealii::DoFTools::make_hanging_node_constraints(fine, hanging);
    hanging.close();

    const auto &fine_fe   = fine.get_fe();
    const auto &coarse_fe = coarse.get_fe();
    std::vector<dealii::types::global_dof_index> fine_face(
      fine_fe.n_dofs_per_face()),
      coarse_face(coarse_fe.n_dofs_per_face());
    auto coarse_cell = coarse.begin_active();
    for (const auto &cell : fine.active_cell_iterators())
      {
        if (!cell->is_artificial() && cell->at_boundary())
          for (const unsigned int f : cell->face_indices())
            {
              if (!cell->face(f)->at_boundary())
                continue;
              cell->face(f)->get_dof_indices(fine_face);
              coarse_cell->face(f)->get_dof_indices(coarse_face);
              for (unsigned int c = 0; c < dim; ++c)
                {
                  bool all = true, one_not_hanging = false;
                  for (unsigned int i = 0; i < fine_face.size(); ++i)
                    if (fine_fe.face_system_to_component_index(i).first == c)
                      {
                        all = all && fine_constraints.is_constrained(fine_face[i]);
                        one_not_hanging = one_not_hanging ||
                                          !hanging.is_constrained(fine_face[i]);
                      }
                  if (!all || !one_not_hanging)
                    continue;
                  for (unsigned int i = 0; i < coarse_face.size(); ++i)
                    if (coarse_fe.face_system_to_component_index(i).first == c &&
                        constraints.can_store_line(coarse_face[i]) &&
                        !constraints.is_constrained(coarse_face[i]))
                      constraints.add_line(coarse_face[i]);
                }
            }
        ++coarse_cell;
      }
  }

  template <int dim>
  std::map<dealii::types::boundary_id, std::vector<bool>>
  clamped_boundary_components(const dealii::DoFHandler<dim>           &dofs,
                              const dealii::AffineConstraints<double> &constraints,
                              const MPI_Comm                           comm)
  {
    const auto &fe = dofs.get_fe();
    std::map<dealii::types::boundary_id, std::vector<unsigned int>> count;
    std::vector<dealii::types::global_dof_index> face_dofs(fe.n_dofs_per_face());
    for (const auto &cell : dofs.active_cell_iterators())
      if (cell->is_locally_owned() && cell->at_boundary())
        for (const auto &face : cell->face_iterators())
          if (face->at_boundary())
            {
              auto &n = count[face->boundary_id()];
              n.resize(dim + 1, 0); // dim clamped counts, then faces
              face->get_dof_indices(face_dofs);
              std::vector<bool> all(dim, true);
              for (unsigned int i = 0; i < face_dofs.size(); ++i)
                all[fe.face_system_to_component_index(i).first] =
                  all[fe.face_system_to_component_index(i).first] &&
                  constraints.is_constrained(face_dofs[i]);
              for (unsigned int c = 0; c < dim; ++c)
                n[c] += all[c] ? 1 : 0;
              ++n[dim];
            }
    std::vector<dealii::types::boundary_id> ids;
    for (const auto &entry : count)
      ids.push_back(entry.first);
    ids = dealii::Utilities::MPI::compute_set_union(ids, comm);
    std::map<dealii::types::boundary_id, std::vector<bool>> clamped;
    for (const auto id : ids)
      {
        std::vector<unsigned int> local = count[id], n(dim + 1);
        local.resize(dim + 1, 0);
        dealii::Utilities::MPI::sum(
          dealii::ArrayView<const unsigned int>(local.data(), local.size()),
          comm, dealii::ArrayView<unsigned int>(n.data(), n.size()));
        std::vector<bool> components(dim);
        bool              any = false;
        for (unsigned int c = 0; c < dim; ++c)
          {
            components[c] = n[dim] > 0 && n[c] == n[dim];
            any           = any || components[c];
          }
        if (any)
          clamped[id] = components;
      }
    return clamped;
  }

  template void
  add_clamped_faces(const dealii::DoFHandler<2> &,
                    const dealii::AffineConstraints<double> &,
                    const dealii::DoFHandler<2> &,
                    dealii::AffineConstraints<double> &);
  template void
  add_clamped_faces(const dealii::DoFHandler<3> &,
                    const dealii::AffineConstraints<double> &,
                    const dealii::DoFHandler<3> &,
                    dealii::AffineConstraints<double> &);
  template std::map<dealii::types::boundary_id, std::vector<bool>>
  clamped_boundary_components(const dealii::DoFHandler<2> &,
                              const dealii::AffineConstraints<double> &,
                              MPI_Comm);
  template std::map<dealii::types::boundary_id, std::vector<bool>>
  clamped_boundary_components(const dealii::DoFHandler<3> &,
                              const dealii::AffineConstraints<double> &,
                              MPI_Comm);
} // namespace vbe
