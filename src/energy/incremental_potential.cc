#include <vbe/energy/incremental_potential.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/tensor.h>

#include <limits>

namespace vbe
{
  template <int dim>
  IncrementalPotential<dim>::IncrementalPotential(
    const Discretization<dim> &discretization)
    : disc(discretization)
  {
    disc.reinit_ghosted_vector(ghosted_u);
    disc.reinit_ghosted_vector(ghosted_dx);
  }

  template <int dim>
  void
  IncrementalPotential<dim>::add_term(
    std::shared_ptr<const EnergyTerm<dim>> term)
  {
    energy_terms.push_back(std::move(term));
  }

  template <int dim>
  PotentialValue
  IncrementalPotential<dim>::evaluate(const VectorType     &u,
                                      const EvaluationLevel level,
                                      VectorType           *gradient,
                                      MatrixType           *hessian,
                                      const HessianProjection projection) const
  {
    const bool need_gradient = level != EvaluationLevel::value;
    const bool need_hessian  = level == EvaluationLevel::hessian;
    Assert(!need_gradient || gradient != nullptr, dealii::ExcInternalError());
    Assert(!need_hessian || hessian != nullptr, dealii::ExcInternalError());

    ghosted_u = u;
    if (need_gradient)
      *gradient = 0.0;
    if (need_hessian)
      *hessian = 0.0;

    const auto        &fe     = disc.fe;
    const unsigned int n_dofs = fe.n_dofs_per_cell();
    dealii::FEValues<dim> fe_values(disc.mapping,
                                    fe,
                                    disc.quadrature,
                                    dealii::update_values |
                                      dealii::update_gradients |
                                      dealii::update_JxW_values);
    const unsigned int n_q = disc.quadrature.size();

    dealii::Vector<double>                       local_u(n_dofs);
    std::vector<dealii::Tensor<2, dim>>          F(n_q);
    std::vector<dealii::types::global_dof_index> dof_indices(n_dofs);
    CellContribution                             local;
    if (need_gradient)
      local.gradient.reinit(n_dofs);
    if (need_hessian)
      local.hessian.reinit(n_dofs, n_dofs);

    PotentialValue result;
    result.term_values.assign(energy_terms.size(), 0.0);
    double min_J = std::numeric_limits<double>::max();

    CellData<dim> data;
    data.fe_values     = &fe_values;
    data.dof_component = &disc.dof_component;
    data.local_u       = &local_u;
    data.F             = &F;
    data.projection    = projection;

    for (const auto &cell : disc.dof_handler.active_cell_iterators())
      {
        if (!cell->is_locally_owned())
          continue;
        fe_values.reinit(cell);
        cell->get_dof_values(ghosted_u, local_u);
        for (unsigned int q = 0; q < n_q; ++q)
          {
            F[q] = dealii::unit_symmetric_tensor<dim>();
            for (unsigned int i = 0; i < n_dofs; ++i)
              F[q][disc.dof_component[i]] +=
                local_u(i) * fe_values.shape_grad(i, q);
            min_J = std::min(min_J, dealii::determinant(F[q]));
          }

        data.cell    = cell;
        local.value     = 0.0;
        local.magnitude = 0.0;
        local.feasible  = true;
        if (need_gradient)
          local.gradient = 0.0;
        if (need_hessian)
          local.hessian = 0.0;
        for (unsigned int t = 0; t < energy_terms.size(); ++t)
          {
            const double before = local.value;
            energy_terms[t]->add_cell_contribution(data, level, local);
            result.term_values[t] += local.value - before;
            if (!local.feasible)
              break;
          }
        if (!local.feasible)
          {
            result.feasible = false;
            break;
          }
        result.value += local.value;
        result.magnitude += local.magnitude;

        if (need_gradient)
          {
            cell->get_dof_indices(dof_indices);
            if (need_hessian)
              disc.homogeneous_constraints.distribute_local_to_global(
                local.hessian, local.gradient, dof_indices, *hessian, *gradient);
            else
              disc.homogeneous_constraints.distribute_local_to_global(
                local.gradient, dof_indices, *gradient);
          }
      }

    // Collective calls: every rank takes part, feasible or not.
    if (need_gradient)
      gradient->compress(dealii::VectorOperation::add);
    if (need_hessian)
      hessian->compress(dealii::VectorOperation::add);

    const MPI_Comm comm = disc.communicator();
    result.feasible =
      dealii::Utilities::MPI::min(result.feasible ? 1 : 0, comm) == 1;
    result.min_J = dealii::Utilities::MPI::min(min_J, comm);
    if (!result.feasible)
      {
        result.value = std::numeric_limits<double>::infinity();
        return result;
      }
    result.value     = dealii::Utilities::MPI::sum(result.value, comm);
    result.magnitude = dealii::Utilities::MPI::sum(result.magnitude, comm);
    for (double &v : result.term_values)
      v = dealii::Utilities::MPI::sum(v, comm);
    return result;
  }

  template <int dim>
  double
  IncrementalPotential<dim>::max_feasible_step(const VectorType &u,
                                               const VectorType &dx) const
  {
    ghosted_u  = u;
    ghosted_dx = dx;
    const auto        &fe     = disc.fe;
    const unsigned int n_dofs = fe.n_dofs_per_cell();
    const unsigned int n_q    = disc.quadrature.size();
    dealii::FEValues<dim> fe_values(disc.mapping, fe, disc.quadrature,
                                    dealii::update_gradients);
    dealii::Vector<double>              local_u(n_dofs), local_dx(n_dofs);
    std::vector<dealii::Tensor<2, dim>> F(n_q), dF(n_q);
    CellData<dim>                       data;
    data.fe_values     = &fe_values;
    data.dof_component = &disc.dof_component;
    data.local_u       = &local_u;
    data.F             = &F;

    double step = std::numeric_limits<double>::infinity();
    for (const auto &cell : disc.dof_handler.active_cell_iterators())
      {
        if (!cell->is_locally_owned())
          continue;
        fe_values.reinit(cell);
        cell->get_dof_values(ghosted_u, local_u);
        cell->get_dof_values(ghosted_dx, local_dx);
        for (unsigned int q = 0; q < n_q; ++q)
          {
            F[q]  = dealii::unit_symmetric_tensor<dim>();
            dF[q] = 0;
            for (unsigned int i = 0; i < n_dofs; ++i)
              {
                const auto &grad = fe_values.shape_grad(i, q);
                F[q][disc.dof_component[i]] += local_u(i) * grad;
                dF[q][disc.dof_component[i]] += local_dx(i) * grad;
              }
          }
        data.cell = cell;
        for (const auto &term : energy_terms)
          step = std::min(step, term->max_feasible_step(data, dF));
      }
    return dealii::Utilities::MPI::min(step, disc.communicator());
  }

  template class IncrementalPotential<2>;
  template class IncrementalPotential<3>;
} // namespace vbe
