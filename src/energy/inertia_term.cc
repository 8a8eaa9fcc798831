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
  }

  template <int dim>
  void
  InertiaTerm<dim>::set_step(const double time_step, const VectorType &predictor)
  {
    inverse_dt_squared = 1.0 / (time_step * time_step);
    chi                = predictor; // imports the ghost entries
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
        Tensor<1, dim> d, u;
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
          {
            const double Ni = fe_values.shape_value(i, q) * weight;
            out.gradient(i) += Ni * d[component[i]];
            if (level == EvaluationLevel::hessian)
              for (unsigned int j = 0; j < n_dofs; ++j)
                if (component[j] == component[i])
                  out.hessian(i, j) += Ni * fe_values.shape_value(j, q);
          }
      }
  }

  template class InertiaTerm<2>;
  template class InertiaTerm<3>;
} // namespace vbe
