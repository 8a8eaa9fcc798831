#include <vbe/energy/inertia_term.h>

namespace vbe
{
  template <int dim>
  InertiaTerm<dim>::InertiaTerm(
    const Discretization<dim>                    &discretization,
    std::map<dealii::types::material_id, double> densities_,
    const bool                                    lumped_)
    : densities(std::move(densities_))
    , lumped(lumped_)
  {
    discretization.reinit_ghosted_vector(chi);
    const auto &fe = discretization.fe;
    dofs_of_component.assign(dim,
                             std::vector<unsigned int>(fe.base_element(0).n_dofs_per_cell()));
    for (unsigned int i = 0; i < fe.n_dofs_per_cell(); ++i)
      {
        const auto [component, shape] = fe.system_to_component_index(i);
        dofs_of_component[component][shape] = i;
      }
  }

  template <int dim>
  void
  InertiaTerm<dim>::set_step(const double time_step, const VectorType &predictor)
  {
    inverse_dt_squared = 1.0 / (time_step * time_step);
    chi                = predictor; // imports the ghost entries
    ++n_steps_set;
  }

  template <int dim>
  void
  InertiaTerm<dim>::add_cell_contribution(const CellData<dim> &cell,
                                          const EvaluationLevel level,
                                          CellContribution     &out) const
  {
    const auto        &fe_values = *cell.fe_values;
    const auto        &component = *cell.dof_component;
    const unsigned int n_dofs    = fe_values.dofs_per_cell;
    const double       factor =
      densities.at(cell.cell->material_id()) * inverse_dt_squared;

    dealii::Vector<double> &local_difference = *cell.scratch;
    cell.cell->get_dof_values(chi, local_difference);
    for (unsigned int i = 0; i < n_dofs; ++i)
      local_difference(i) = (*cell.local_u)(i) - local_difference(i);

    if (lumped)
      {
        // Row sums of the consistent mass: m_i = int rho N_i (partition of
        // unity), positive for Lagrange elements on quadrilaterals/hexahedra.
        for (unsigned int i = 0; i < n_dofs; ++i)
          {
            double m = 0.0;
            for (const unsigned int q : fe_values.quadrature_point_indices())
              m += fe_values.shape_value(i, q) * fe_values.JxW(q);
            m *= factor;
            const double d = local_difference(i);
            out.value += 0.5 * m * d * d;
            out.magnitude += 0.5 * m * (d * d + (*cell.local_u)(i) * (*cell.local_u)(i));
            if (level != EvaluationLevel::value)
              out.gradient(i) += m * d;
            if (level == EvaluationLevel::hessian)
              out.hessian(i, i) += m;
          }
        return;
      }

    for (const unsigned int q : fe_values.quadrature_point_indices())
      {
        dealii::Tensor<1, dim> d, u;
        for (unsigned int i = 0; i < n_dofs; ++i)
          {
            d[component[i]] += fe_values.shape_value(i, q) * local_difference(i);
            u[component[i]] += fe_values.shape_value(i, q) * (*cell.local_u)(i);
          }
        const double weight = factor * fe_values.JxW(q);
        out.value += 0.5 * weight * (d * d);
        out.magnitude += 0.5 * weight * (d * d + u * u);
        if (level == EvaluationLevel::value)
          continue;
        for (unsigned int i = 0; i < n_dofs; ++i)
          out.gradient(i) +=
            fe_values.shape_value(i, q) * weight * d[component[i]];
      }
    if (level != EvaluationLevel::hessian)
      return;
    // M is block diagonal over components with the same scalar block
    // m_ab = int rho N_a N_b in each: form m_ab once (symmetric, a sum over
    // the quadrature points that are contiguous in FEValues), add it dim
    // times.
    const auto        &scalar_dofs = dofs_of_component[0];
    const unsigned int n_shapes    = scalar_dofs.size();
    const unsigned int n_q         = fe_values.n_quadrature_points;
    for (unsigned int a = 0; a < n_shapes; ++a)
      for (unsigned int b = a; b < n_shapes; ++b)
        {
          double m = 0.0;
          for (unsigned int q = 0; q < n_q; ++q)
            m += fe_values.shape_value(scalar_dofs[a], q) *
                 fe_values.shape_value(scalar_dofs[b], q) * fe_values.JxW(q);
          m *= factor;
          for (const auto &dofs : dofs_of_component)
            {
              out.hessian(dofs[a], dofs[b]) += m;
              if (b != a)
                out.hessian(dofs[b], dofs[a]) += m;
            }
        }
  }

  template class InertiaTerm<2>;
  template class InertiaTerm<3>;
} // namespace vbe
