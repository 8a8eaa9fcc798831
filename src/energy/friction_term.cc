#include <vbe/energy/friction_smoothing.h>
#include <vbe/energy/friction_term.h>

#include <cmath>

namespace vbe
{
  template <int dim>
  FrictionTerm<dim>::FrictionTerm(const Discretization<dim>               &d,
                                  std::shared_ptr<const ContactTerm<dim>> c,
                                  const double coefficient,
                                  const double slip_velocity)
    : disc(d)
    , contact(std::move(c))
    , mu(coefficient)
    , eps_v(slip_velocity)
    , lagged(d.triangulation.n_active_cells())
  {}

  template <int dim>
  std::array<double, 2>
  FrictionTerm<dim>::smoothed_norm(const double y, const double eps)
  {
    const SmoothedNorm f = vbe::smoothed_norm(y, eps);
    return {{f.f0, f.f1}};
  }

  template <int dim>
  void
  FrictionTerm<dim>::begin_step(const VectorType &u_n, const double dt)
  {
    eps = eps_v * dt;
    VectorType ghosted;
    disc.reinit_ghosted_vector(ghosted);
    ghosted = u_n;
    dealii::Vector<double> local(disc.fe.n_dofs_per_cell());
    const unsigned int     n_obstacles = contact->n_obstacles();
    for (const auto &cell : disc.dof_handler.active_cell_iterators())
      {
        const auto &nodes = contact->nodes_of(cell->active_cell_index());
        auto       &lag   = lagged[cell->active_cell_index()];
        lag.assign(nodes.size() * n_obstacles, Lagged());
        if (nodes.empty())
          continue;
        cell->get_dof_values(ghosted, local);
        for (unsigned int i = 0; i < nodes.size(); ++i)
          {
            const dealii::Point<dim> x = nodes[i].position(local);
            for (unsigned int k = 0; k < n_obstacles; ++k)
              {
                Lagged     &l = lag[i * n_obstacles + k];
                const double d = contact->distance(k, x, l.n, nullptr);
                l.lambda       = contact->normal_force(d, nodes[i].weight);
                l.x_n          = x;
              }
          }
      }
  }

  template <int dim>
  void
  FrictionTerm<dim>::add_cell_contribution(const CellData<dim> &cell,
                                           const EvaluationLevel level,
                                           CellContribution     &out) const
  {
    const auto &nodes = contact->nodes_of(cell.cell->active_cell_index());
    const auto &lag   = lagged[cell.cell->active_cell_index()];
    if (nodes.empty() || lag.size() != nodes.size() * contact->n_obstacles())
      return;
    const auto        &u           = *cell.local_u;
    const unsigned int n_obstacles = contact->n_obstacles();
    for (unsigned int i = 0; i < nodes.size(); ++i)
      for (unsigned int k = 0; k < n_obstacles; ++k)
        {
          const Lagged &l = lag[i * n_obstacles + k];
          if (l.lambda <= 0)
            continue;
          dealii::Tensor<1, dim> slip;
          for (unsigned int c = 0; c < dim; ++c)
            slip[c] = nodes[i].X[c] + u(nodes[i].local_dofs[c]) - l.x_n[c];
          slip -= (slip * l.n) * l.n; // u_t = P (x - x_n)
          const double y = slip.norm();
          const SmoothedNorm f = vbe::smoothed_norm(y, eps);
          const double       s = mu * l.lambda;
          out.value += s * f.f0;
          out.magnitude += std::abs(s * f.f0);
          if (level == EvaluationLevel::value)
            continue;
          const double g = f.f1_over_y;
          for (unsigned int c = 0; c < dim; ++c)
            out.gradient(nodes[i].local_dofs[c]) += s * g * slip[c];
          if (level != EvaluationLevel::hessian)
            continue;
          const double h = f.h;
          for (unsigned int a = 0; a < dim; ++a)
            for (unsigned int b = 0; b < dim; ++b)
              {
                const double P = (a == b ? 1.0 : 0.0) - l.n[a] * l.n[b];
                out.hessian(nodes[i].local_dofs[a], nodes[i].local_dofs[b]) +=
                  s * (g * P + h * slip[a] * slip[b]);
              }
        }
  }

  template <int dim>
  void
  FrictionTerm<dim>::add_nodal_forces(const VectorType  &u,
                                      const unsigned int k,
                                      VectorType        &force) const
  {
    VectorType ghosted;
    disc.reinit_ghosted_vector(ghosted);
    ghosted = u;
    const unsigned int     n_obstacles = contact->n_obstacles();
    dealii::Vector<double> local(disc.fe.n_dofs_per_cell());
    std::vector<dealii::types::global_dof_index> dofs(disc.fe.n_dofs_per_cell());
    std::vector<dealii::types::global_dof_index> rows;
    std::vector<double>                          values;
    for (const auto &cell : disc.dof_handler.active_cell_iterators())
      {
        const auto &nodes = contact->nodes_of(cell->active_cell_index());
        const auto &lag   = lagged[cell->active_cell_index()];
        if (nodes.empty() || lag.size() != nodes.size() * n_obstacles)
          continue;
        cell->get_dof_values(ghosted, local);
        cell->get_dof_indices(dofs);
        for (unsigned int i = 0; i < nodes.size(); ++i)
          {
            const Lagged &l = lag[i * n_obstacles + k];
            if (l.lambda <= 0)
              continue;
            // as in add_cell_contribution: -mu lambda f0'(y) u_t / y
            dealii::Tensor<1, dim> slip = nodes[i].position(local) - l.x_n;
            slip -= (slip * l.n) * l.n;
            const SmoothedNorm f = vbe::smoothed_norm(slip.norm(), eps);
            for (unsigned int c = 0; c < dim; ++c)
              {
                rows.push_back(dofs[nodes[i].local_dofs[c]]);
                values.push_back(-mu * l.lambda * f.f1_over_y * slip[c]);
              }
          }
      }
    force.add(rows, values);
  }

  template class FrictionTerm<2>;
  template class FrictionTerm<3>;
} // namespace vbe
