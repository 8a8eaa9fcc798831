#include <vbe/energy/surface_friction_term.h>

#include <limits>

namespace vbe
{
  template <int dim>
  SurfaceFrictionTerm<dim>::SurfaceFrictionTerm(
      std::shared_ptr<const SurfaceContactTerm<dim>> c,
      const double                                   coefficient,
      const double                                   slip_velocity)
      : contact(std::move(c)), mu(coefficient), eps_v(slip_velocity)
  {
  }

  template <int dim>
  void
  SurfaceFrictionTerm<dim>::begin_step(const VectorType &u_n, const double dt)
  {
    eps                     = eps_v * dt;
    x_n                     = contact->positions(u_n);
    const double d_hat      = contact->barrier_distance();
    const auto   candidates = find_contact_candidates(
        contact->surface(), x_n, x_n, d_hat, contact->self_contact_pairs());
    lagged = lag_friction_pairs(contact->surface(),
                                contact->quadrature_weights(),
                                candidates,
                                x_n,
                                d_hat,
                                contact->stiffness());
  }

  template <int dim>
  GlobalContribution
  SurfaceFrictionTerm<dim>::evaluate(const VectorType     &u,
                                     const EvaluationLevel level,
                                     HessianProjection) const
  {
    GlobalContribution result;
    if (lagged.empty())
      return result;
    const auto x = contact->positions(u);
    const auto D = evaluate_pair_friction(
        lagged, x, x_n, mu, eps, level == EvaluationLevel::hessian);
    result.value     = D.value;
    result.magnitude = D.magnitude;
    if (level != EvaluationLevel::value)
      contact->add_rows(D.gradient, D.hessian, false, result);
    return result;
  }

  template <int dim>
  std::vector<dealii::Tensor<1, dim>>
  SurfaceFrictionTerm<dim>::body_forces(const VectorType &u) const
  {
    const auto                         &surface = contact->surface();
    std::vector<dealii::Tensor<1, dim>> forces(surface.n_bodies);
    if (lagged.empty())
      return forces;
    const auto D = evaluate_pair_friction(
        lagged, contact->positions(u), x_n, mu, eps, false);
    for (std::size_t k = 0; k < D.gradient.size(); ++k)
      forces[surface.body[k]] -= D.gradient[k];
    return forces;
  }

  template <int dim>
  std::vector<PairGradient<dim>>
  SurfaceFrictionTerm<dim>::pair_gradients(const VectorType &u) const
  {
    if (lagged.empty())
      return {};
    return evaluate_pair_friction(lagged, contact->positions(u), x_n, mu, eps,
                                  false, true)
      .pairs;
  }

  template <int dim>
  std::vector<typename SurfaceFrictionTerm<dim>::Coupling>
  SurfaceFrictionTerm<dim>::couplings(const VectorType &) const
  {
    std::vector<std::array<unsigned int, FrictionPair<dim>::n_vertices>> sets;
    for (const auto &pair : lagged)
      sets.push_back(pair.vertices);
    return contact->couplings_of(sets);
  }

  template <int dim>
  double
  SurfaceFrictionTerm<dim>::max_feasible_step(const VectorType &,
                                              const VectorType &,
                                              double) const
  {
    return std::numeric_limits<double>::infinity();
  }

  template class SurfaceFrictionTerm<2>;
  template class SurfaceFrictionTerm<3>;
} // namespace vbe
