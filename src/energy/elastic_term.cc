#include <vbe/energy/elastic_term.h>

#include <array>
#include <cmath>
#include <stdexcept>

namespace vbe
{
  template <int dim>
  ElasticTerm<dim>::ElasticTerm(
    std::map<dealii::types::material_id, std::shared_ptr<const Material<dim>>>
                      materials_,
    HessianProjection projection_)
    : materials(std::move(materials_))
    , projection(projection_)
  {}

  template <int dim>
  const Material<dim> &
  ElasticTerm<dim>::material(const dealii::types::material_id id) const
  {
    const auto it = materials.find(id);
    if (it == materials.end())
      throw std::invalid_argument("no material for material id " +
                                  std::to_string(id));
    return *it->second;
  }

  template <int dim>
  void
  ElasticTerm<dim>::add_cell_contribution(const CellData<dim> &cell,
                                          const EvaluationLevel level,
                                          CellContribution     &out) const
  {
    const auto          &fe_values = *cell.fe_values;
    const auto          &component = *cell.dof_component;
    const Material<dim> &model     = material(cell.cell->material_id());
    const unsigned int   n_dofs    = fe_values.dofs_per_cell;

    Tensor<2, dim> P;
    Tensor<4, dim> A;
    // w[i][k] = grad N_i . A[c_i][.][k][.]: the row of dof i against
    // component k, so that K_ij = w[i][c_j] . grad N_j (dim^2 less work).
    std::vector<std::array<Tensor<1, dim>, dim>> w(
      level == EvaluationLevel::hessian ? n_dofs : 0);

    for (const unsigned int q : fe_values.quadrature_point_indices())
      {
        const Tensor<2, dim> &F   = (*cell.F)[q];
        const double          JxW = fe_values.JxW(q);
        if (!model.defined_for_inverted() && !(determinant(F) > 0.0))
          {
            out.feasible = false;
            return;
          }
        const double psi = model.energy_density(F);
        if (!std::isfinite(psi))
          {
            out.feasible = false;
            return;
          }
        out.value += psi * JxW;
        if (level == EvaluationLevel::value)
          continue;

        if (level == EvaluationLevel::hessian)
          model.stress_and_tangent(F, P, A);
        else
          P = model.first_piola_stress(F);

        for (unsigned int i = 0; i < n_dofs; ++i)
          {
            const Tensor<1, dim> &grad_N = fe_values.shape_grad(i, q);
            out.gradient(i) += (P[component[i]] * grad_N) * JxW;
          }
        if (level != EvaluationLevel::hessian)
          continue;

        for (unsigned int i = 0; i < n_dofs; ++i)
          {
            const Tensor<1, dim> grad_N = fe_values.shape_grad(i, q) * JxW;
            const unsigned int   c      = component[i];
            for (unsigned int k = 0; k < dim; ++k)
              {
                Tensor<1, dim> row;
                for (unsigned int J = 0; J < dim; ++J)
                  for (unsigned int L = 0; L < dim; ++L)
                    row[L] += grad_N[J] * A[c][J][k][L];
                w[i][k] = row;
              }
          }
        for (unsigned int i = 0; i < n_dofs; ++i)
          for (unsigned int j = 0; j < n_dofs; ++j)
            out.hessian(i, j) += w[i][component[j]] * fe_values.shape_grad(j, q);
      }
  }

  template class ElasticTerm<2>;
  template class ElasticTerm<3>;
} // namespace vbe
