#include <vbe/fem/discretization.h>
#include <vbe/fem/rigid_body_modes.h>
#include <vbe/scene/mesh_factory.h>

#include <deal.II/base/function_parser.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/numerics/vector_tools.h>

#include <map>

namespace vbe
{
  namespace
  {
    template <int dim>
    std::string
    variables(const bool with_time)
    {
      std::string v = dim == 2 ? "x,y" : "x,y,z";
      return with_time ? v + ",t" : v;
    }
  } // namespace

  template <int dim>
  Discretization<dim>::Discretization(const Scene &scene_,
                                      MPI_Comm     communicator)
    : triangulation(communicator)
    , fe(dealii::FE_Q<dim>(scene_.discretization.fe_degree), dim)
    , quadrature(scene_.discretization.quadrature_points > 0 ?
                   scene_.discretization.quadrature_points :
                   scene_.discretization.fe_degree + 1)
    , mapping()
    , dof_handler(triangulation)
    , mpi_communicator(communicator)
    , scene(scene_)
  {
    create_mesh(scene, triangulation);
    const auto box = dealii::GridTools::compute_bounding_box(triangulation);
    size_of_body =
      dealii::Utilities::MPI::max(box.get_boundary_points().first.distance(
                                    box.get_boundary_points().second),
                                  communicator);

    dof_handler.distribute_dofs(fe);
    owned_dofs = dof_handler.locally_owned_dofs();
    dealii::DoFTools::extract_locally_relevant_dofs(dof_handler, relevant_dofs);

    dof_component.resize(fe.n_dofs_per_cell());
    for (unsigned int i = 0; i < fe.n_dofs_per_cell(); ++i)
      dof_component[i] = fe.system_to_component_index(i).first;

    homogeneous_constraints.reinit(relevant_dofs);
    dealii::DoFTools::make_hanging_node_constraints(dof_handler,
                                                    homogeneous_constraints);
    const dealii::Functions::ZeroFunction<dim> zero(dim);
    for (const auto id : scene.boundary.clamped_ids)
      dealii::VectorTools::interpolate_boundary_values(
        mapping, dof_handler, id, zero, homogeneous_constraints);
    for (const auto id : scene.boundary.prescribed_ids)
      dealii::VectorTools::interpolate_boundary_values(
        mapping, dof_handler, id, zero, homogeneous_constraints);
    homogeneous_constraints.close();

    dealii::DynamicSparsityPattern dsp(relevant_dofs);
    dealii::DoFTools::make_sparsity_pattern(dof_handler,
                                            dsp,
                                            homogeneous_constraints,
                                            false);
    dealii::SparsityTools::distribute_sparsity_pattern(dsp,
                                                       owned_dofs,
                                                       communicator,
                                                       relevant_dofs);
    sparsity.reinit(owned_dofs, owned_dofs, dsp, communicator);
  }

  template <int dim>
  void
  Discretization<dim>::reinit_vector(VectorType &v) const
  {
    v.reinit(owned_dofs, mpi_communicator);
  }

  template <int dim>
  void
  Discretization<dim>::reinit_ghosted_vector(VectorType &v) const
  {
    v.reinit(owned_dofs, relevant_dofs, mpi_communicator);
  }

  template <int dim>
  void
  Discretization<dim>::reinit_matrix(MatrixType &m) const
  {
    m.reinit(sparsity);
  }

  template <int dim>
  void
  Discretization<dim>::apply_boundary_values(const double time,
                                             VectorType  &u) const
  {
    std::map<dealii::types::global_dof_index, double> values;
    const dealii::Functions::ZeroFunction<dim>        zero(dim);
    for (const auto id : scene.boundary.clamped_ids)
      dealii::VectorTools::interpolate_boundary_values(
        mapping, dof_handler, id, zero, values);
    if (!scene.boundary.prescribed_ids.empty())
      {
        dealii::FunctionParser<dim> motion(dim);
        motion.initialize(variables<dim>(true),
                          scene.boundary.prescribed_displacement,
                          {{"pi", M_PI}},
                          true);
        motion.set_time(time);
        for (const auto id : scene.boundary.prescribed_ids)
          dealii::VectorTools::interpolate_boundary_values(
            mapping, dof_handler, id, motion, values);
      }
    for (const auto &[dof, value] : values)
      if (owned_dofs.is_element(dof))
        u[dof] = value;
    u.compress(dealii::VectorOperation::insert);
  }

  template <int dim>
  void
  Discretization<dim>::interpolate(const std::string &expressions,
                                   VectorType        &u) const
  {
    dealii::FunctionParser<dim> f(dim);
    f.initialize(variables<dim>(false), expressions, {{"pi", M_PI}});
    dealii::VectorTools::interpolate(mapping, dof_handler, f, u);
  }

  template <int dim>
  std::vector<VectorType>
  Discretization<dim>::rigid_body_modes() const
  {
    return make_rigid_body_modes(mapping, dof_handler);
  }

  template class Discretization<2>;
  template class Discretization<3>;
} // namespace vbe
