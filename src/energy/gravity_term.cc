#include <vbe/energy/gravity_term.h>

#include <cmath>

namespace vbe
{
  template <int dim>
  GravityTerm<dim>::GravityTerm(
    const dealii::Tensor<1, dim>                &gravity_,
    std::map<dealii::types::material_id, double> densities_)
    : gravity(gravity_)
    , densities(std::move(densities_))
  {}

  template <int dim>
  void
  GravityTerm<dim>::add_cell_contribution(const CellData<dim> &cell,
                                          const EvaluationLevel level,
                                          CellContribution     &out) const
  {
    const auto        &fe_values = *cell.fe_values;
    const auto        &component = *cell.dof_component;
    const double       rho       = densities.at(cell.cell->material_id());
    const unsigned int n_dofs    = fe_values.dofs_per_cell;
    for (unsigned int i = 0; i < n_dofs; ++i)
      {
        // int rho g . N_i e_c = rho g_c int N_i
        double integral_N = 0.0;
        for (const unsigned int q : fe_values.quadrature_point_indices())
          integral_N += fe_values.shape_value(i, q) * fe_values.JxW(q);
        const double force = rho * gravity[component[i]] * integral_N;
        out.value -= force * (*cell.local_u)(i);
        out.magnitude += std::abs(force * (*cell.local_u)(i));
        if (level != EvaluationLevel::value)
          out.gradient(i) -= force;
      }
  }

  template class GravityTerm<2>;
  template class GravityTerm<3>;
} // namespace vbe
