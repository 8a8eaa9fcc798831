#include <vbe/energy/elastic_term.h>
#include <vbe/energy/feasible_step.h>
#include <vbe/energy/inertia_term.h>
#include <vbe/energy/matrix_free_energy.h>
#include <vbe/energy/matrix_free_loops.h>

#include <deal.II/fe/fe_values.h>
#include <deal.II/lac/affine_constraints.h>

#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>

namespace vbe
{
  using VA = dealii::VectorizedArray<double>;

  namespace
  {
    /** A linear term -f . u as vectors: f (as the term's gradient -f,
     * unconstrained and condensed) and the cellwise sums of |f|. */
    template <int dim>
    struct LinearTerm
    {
      unsigned int                           index; // among the cell terms
      std::shared_ptr<const EnergyTerm<dim>> term;
      // f's revision the vectors were made at; none yet.
      std::optional<unsigned long>           revision;
      VectorType                             plain, condensed, absolute;
    };

    /** One rank's sums of an evaluation. */
    struct Sums
    {
      std::vector<double> term_values;
      double              magnitude = 0.0;
      double              min_J     = std::numeric_limits<double>::max();
      bool                feasible  = true;
    };

  } // namespace

  template <int dim>
  struct MatrixFreeEnergy<dim>::Data
  {
    const Discretization<dim>              &disc;
    // The discretization's, shared with the mass and the Hessian.
    std::shared_ptr<const dealii::MatrixFree<dim, double>> shared_matrix_free;
    const dealii::MatrixFree<dim, double>  &matrix_free;
    unsigned int                            n_q_points_1d = 0;
    std::shared_ptr<const ElasticTerm<dim>> elastic;
    std::shared_ptr<const InertiaTerm<dim>> inertia;
    unsigned int                            elastic_index = 0;
    unsigned int                            inertia_index = 0;
    unsigned int                            n_terms       = 0;
    mutable std::vector<LinearTerm<dim>>    linear;
    // Per cell batch and lane: the model, its stiffness, the density.
    std::vector<std::array<const Material<dim> *, VA::size()>> models;
    std::vector<VA>                          stiffness, density;
    mutable LevelVector                      u, difference, chi, direction,
      gradient;
    // The predictor's step revision chi was copied at; none yet.
    mutable std::optional<unsigned long>     chi_revision;

    explicit Data(const Discretization<dim> &disc)
      : disc(disc)
      , shared_matrix_free(disc.matrix_free())
      , matrix_free(*shared_matrix_free)
    {}

    /** f of @p linear from its cell contributions at u = 0 (where its
     * gradient is -f), summed plain, condensed and in absolute value. */
    void
    make_linear(LinearTerm<dim> &linear) const;

    /** d = u - chi_n in difference, ghosted (chi copied once per step). */
    void
    update_difference() const;

    /** The per-lane data of every cell batch. */
    void
    make_batch_data();

    /** One cell batch's terms into @p sums (and, with @p need_gradient,
     * its gradient into gradient); false at an infeasible point. */
    template <typename Evaluator>
    bool
    evaluate_batch(Evaluator   &phi,
                   Evaluator   &phi_d,
                   unsigned int batch,
                   bool         need_gradient,
                   Sums        &sums) const;

    /** The linear terms' values and magnitude at the owned @p u_owned, and
     * their gradient added to @p g (if not null). */
    void
    add_linear_terms(const VectorType &u_owned, VectorType *g, Sums &sums) const;
  };

  template <int dim>
  std::string
  MatrixFreeEnergy<dim>::unsupported_reason(
    const Discretization<dim>                                 &disc,
    const std::vector<std::shared_ptr<const EnergyTerm<dim>>> &terms)
  {
    if (disc.is_simplex())
      return "the cells are simplices (sum factorization needs hexahedra)";
    if (!disc.quadrature.is_tensor_product())
      return "the quadrature is not a tensor product";
    unsigned int n_elastic = 0, n_inertia = 0;
    for (const auto &term : terms)
      {
        if (dynamic_cast<const ElasticTerm<dim> *>(term.get()))
          ++n_elastic;
        else if (const auto *inertia =
                   dynamic_cast<const InertiaTerm<dim> *>(term.get()))
          {
            if (inertia->is_lumped())
              return "the mass is lumped";
            ++n_inertia;
          }
        else if (!term->linear_revision())
          return "the term '" + term->name() + "' has no matrix-free evaluation";
      }
    if (n_elastic > 1 || n_inertia > 1)
      return "more than one elastic or inertia term";
    return "";
  }

  template <int dim>
  MatrixFreeEnergy<dim>::MatrixFreeEnergy(
    const Discretization<dim>                                 &disc,
    const std::vector<std::shared_ptr<const EnergyTerm<dim>>> &terms)
  {
    const std::string reason = unsupported_reason(disc, terms);
    if (!reason.empty())
      throw std::invalid_argument("no matrix-free evaluation: " + reason);
    data       = std::make_unique<Data>(disc);
    Data &d    = *data;
    d.n_terms  = terms.size();
    for (unsigned int t = 0; t < terms.size(); ++t)
      if (auto elastic = std::dynamic_pointer_cast<const ElasticTerm<dim>>(terms[t]))
        {
          d.elastic       = elastic;
          d.elastic_index = t;
        }
      else if (auto inertia =
                 std::dynamic_pointer_cast<const InertiaTerm<dim>>(terms[t]))
        {
          d.inertia       = inertia;
          d.inertia_index = t;
        }
      else
        d.linear.push_back({t, terms[t], std::nullopt, {}, {}, {}});

    const dealii::Quadrature<1> quadrature_1d =
      disc.quadrature.get_tensor_basis()[0];
    d.n_q_points_1d = quadrature_1d.size();
    d.make_batch_data();
    d.matrix_free.initialize_dof_vector(d.u);
    d.matrix_free.initialize_dof_vector(d.gradient);
    if (d.inertia)
      {
        d.matrix_free.initialize_dof_vector(d.difference);
        d.matrix_free.initialize_dof_vector(d.chi);
      }
  }

  template <int dim>
  MatrixFreeEnergy<dim>::~MatrixFreeEnergy() = default;

  template <int dim>
  void
  MatrixFreeEnergy<dim>::Data::make_batch_data()
  {
    const unsigned int n_batches = matrix_free.n_cell_batches();
    models.assign(n_batches, {});
    stiffness.assign(n_batches, VA(0.0));
    density.assign(n_batches, VA(0.0));
    for (unsigned int batch = 0; batch < n_batches; ++batch)
      for (unsigned int lane = 0;
           lane < matrix_free.n_active_entries_per_cell_batch(batch);
           ++lane)
        {
          const auto id = matrix_free.get_cell_iterator(batch, lane)->material_id();
          models[batch][lane] = elastic ? &elastic->material(id) : nullptr;
          stiffness[batch][lane] = elastic ? elastic->stiffness(id) : 0.0;
          density[batch][lane]   = inertia ? inertia->density(id) : 0.0;
        }
  }

  template <int dim>
  void
  MatrixFreeEnergy<dim>::Data::make_linear(LinearTerm<dim> &l) const
  {
    const unsigned int n_dofs = disc.fe.n_dofs_per_cell();
    dealii::FEValues<dim> fe_values(disc.mapping, disc.fe, disc.quadrature,
                                    dealii::update_values |
                                      dealii::update_gradients |
                                      dealii::update_quadrature_points |
                                      dealii::update_JxW_values);
    const dealii::Vector<double>        zero(n_dofs);
    dealii::Vector<double>              scratch(n_dofs), magnitude(n_dofs);
    const std::vector<dealii::Tensor<2, dim>> F(
      disc.quadrature.size(), dealii::unit_symmetric_tensor<dim>());
    std::vector<dealii::types::global_dof_index> dofs(n_dofs);
    dealii::AffineConstraints<double>            none;
    none.close();
    disc.reinit_vector(l.plain);
    disc.reinit_vector(l.condensed);
    disc.reinit_vector(l.absolute);
    CellContribution out;
    out.gradient.reinit(n_dofs);
    for (const auto &cell : disc.dof_handler.active_cell_iterators())
      {
        if (!cell->is_locally_owned())
          continue;
        fe_values.reinit(cell);
        CellData<dim> cell_data;
        cell_data.cell          = cell;
        cell_data.fe_values     = &fe_values;
        cell_data.dof_component = &disc.dof_component;
        cell_data.local_u       = &zero;
        cell_data.F             = &F;
        cell_data.scratch       = &scratch;
        out.gradient = 0.0;
        l.term->add_cell_contribution(cell_data, EvaluationLevel::gradient, out);
        cell->get_dof_indices(dofs);
        for (unsigned int i = 0; i < n_dofs; ++i)
          magnitude(i) = std::abs(out.gradient(i));
        none.distribute_local_to_global(out.gradient, dofs, l.plain);
        none.distribute_local_to_global(magnitude, dofs, l.absolute);
        disc.homogeneous_constraints.distribute_local_to_global(out.gradient,
                                                                dofs,
                                                                l.condensed);
      }
    l.plain.compress(dealii::VectorOperation::add);
    l.absolute.compress(dealii::VectorOperation::add);
    l.condensed.compress(dealii::VectorOperation::add);
    l.revision = l.term->linear_revision();
  }

  template <int dim>
  void
  MatrixFreeEnergy<dim>::Data::update_difference() const
  {
    if (chi_revision != inertia->step_revision())
      {
        const VectorType &predictor = inertia->predictor();
        unsigned int      k         = 0;
        for (const auto i : disc.owned_dofs)
          chi.local_element(k++) = predictor[i];
        chi_revision = inertia->step_revision();
      }
    for (unsigned int k = 0; k < difference.locally_owned_size(); ++k)
      difference.local_element(k) = u.local_element(k) - chi.local_element(k);
    difference.update_ghost_values();
  }

  namespace
  {
    /** One lane of a batch's gradient at a point. */
    template <int dim>
    dealii::Tensor<2, dim>
    lane_of(const dealii::Tensor<1, dim, dealii::Tensor<1, dim, VA>> &grad,
            const unsigned int                                       lane)
    {
      dealii::Tensor<2, dim> G;
      for (unsigned int c = 0; c < dim; ++c)
        for (unsigned int J = 0; J < dim; ++J)
          G[c][J] = grad[c][J][lane];
      return G;
    }

    /**
     * The elastic term at quadrature point @p q of a batch (F per lane):
     * psi, |F|^2 and, with @p stress, P submitted as the gradient's flux.
     * False at an infeasible point.
     */
    template <int dim, typename Evaluator, typename Models>
    bool
    elastic_at_point(Evaluator         &phi,
                     const unsigned int q,
                     const unsigned int n_lanes,
                     const Models      &models,
                     const VA          &stiffness,
                     const bool         stress,
                     const bool         elastic,
                     Sums              &sums,
                     double            &elastic_value)
    {
      const auto grad = phi.get_gradient(q);
      const VA   JxW  = phi.JxW(q);
      dealii::Tensor<1, dim, dealii::Tensor<1, dim, VA>> P;
      for (unsigned int lane = 0; lane < n_lanes; ++lane)
        {
          const dealii::Tensor<2, dim> F =
            dealii::unit_symmetric_tensor<dim>() + lane_of<dim>(grad, lane);
          const double                 J = dealii::determinant(F);
          sums.min_J = std::min(sums.min_J, J);
          if (!elastic)
            continue;
          const Material<dim> &model = *models[lane];
          if (!model.defined_for_inverted() && !(J > 0.0))
            return false;
          const double psi = model.energy_density(F);
          if (!std::isfinite(psi))
            return false;
          elastic_value += psi * JxW[lane];
          sums.magnitude += stiffness[lane] * scalar_product(F, F) * JxW[lane];
          if (!stress)
            continue;
          const dealii::Tensor<2, dim> P_lane = model.first_piola_stress(F);
          for (unsigned int c = 0; c < dim; ++c)
            for (unsigned int K = 0; K < dim; ++K)
              P[c][K][lane] = P_lane[c][K];
        }
      if (stress && elastic)
        phi.submit_gradient(P, q);
      return true;
    }
  } // namespace

  template <int dim>
  template <typename Evaluator>
  bool
  MatrixFreeEnergy<dim>::Data::evaluate_batch(Evaluator         &phi,
                                              Evaluator         &phi_d,
                                              const unsigned int batch,
                                              const bool         need_gradient,
                                              Sums              &sums) const
  {
    const bool with_elastic = elastic != nullptr;
    const auto flags = inertia ? dealii::EvaluationFlags::values |
                                   dealii::EvaluationFlags::gradients :
                                 dealii::EvaluationFlags::gradients;
    phi.reinit(batch);
    // The iterate as it is: its boundary values are not zero.
    phi.read_dof_values_plain(u);
    phi.evaluate(flags);
    if (inertia)
      {
        phi_d.reinit(batch);
        phi_d.read_dof_values_plain(difference);
        phi_d.evaluate(dealii::EvaluationFlags::values);
      }
    const unsigned int n_lanes = matrix_free.n_active_entries_per_cell_batch(batch);
    const double weight = inertia ? inertia->mass_weight() : 0.0;
    double       elastic_value = 0.0, kinetic = 0.0;
    for (const unsigned int q : phi.quadrature_point_indices())
      {
        if (!elastic_at_point<dim>(phi, q, n_lanes, models[batch],
                                   stiffness[batch], need_gradient,
                                   with_elastic, sums, elastic_value))
          return false;
        if (!inertia)
          continue;
        const auto difference_q = phi_d.get_value(q);
        const auto value_q      = phi.get_value(q);
        const VA   rho_w = weight * density[batch]; // submit_value adds JxW
        const VA   w     = rho_w * phi.JxW(q);
        const VA   dd = difference_q * difference_q, uu = value_q * value_q;
        for (unsigned int lane = 0; lane < n_lanes; ++lane)
          {
            kinetic += 0.5 * w[lane] * dd[lane];
            sums.magnitude += 0.5 * w[lane] * (dd[lane] + uu[lane]);
          }
        if (need_gradient)
          phi.submit_value(rho_w * difference_q, q);
      }
    if (with_elastic)
      sums.term_values[elastic_index] += elastic_value;
    if (inertia)
      sums.term_values[inertia_index] += kinetic;
    const auto integrate_flags =
      (with_elastic ? dealii::EvaluationFlags::gradients :
                      dealii::EvaluationFlags::nothing) |
      (inertia ? dealii::EvaluationFlags::values :
                 dealii::EvaluationFlags::nothing);
    if (need_gradient && integrate_flags != dealii::EvaluationFlags::nothing)
      {
        phi.integrate(integrate_flags);
        phi.distribute_local_to_global(gradient);
      }
    return true;
  }

  template <int dim>
  void
  MatrixFreeEnergy<dim>::Data::add_linear_terms(const VectorType &u_owned,
                                                VectorType       *g,
                                                Sums             &sums) const
  {
    const double *values = u_owned.trilinos_vector()[0];
    for (auto &l : linear)
      {
        if (l.revision != l.term->linear_revision())
          make_linear(l);
        const double *f     = l.plain.trilinos_vector()[0];
        const double *a     = l.absolute.trilinos_vector()[0];
        double        value = 0.0;
        for (unsigned int k = 0; k < u_owned.locally_owned_size(); ++k)
          {
            value += f[k] * values[k];
            sums.magnitude += a[k] * std::abs(values[k]);
          }
        sums.term_values[l.index] = value;
        if (g != nullptr)
          g->add(1.0, l.condensed);
      }
  }

  template <int dim>
  PotentialValue
  MatrixFreeEnergy<dim>::evaluate(const VectorType     &u,
                                  const EvaluationLevel level,
                                  VectorType           *gradient) const
  {
    AssertThrow(level != EvaluationLevel::hessian,
                dealii::ExcMessage("MatrixFreeEnergy: no Hessian"));
    Data      &d             = *data;
    const bool need_gradient = level != EvaluationLevel::value;
    copy_owned(d.u, u);
    d.u.update_ghost_values();
    if (d.inertia)
      d.update_difference();
    if (need_gradient)
      d.gradient = 0.0;

    Sums sums;
    sums.term_values.assign(d.n_terms, 0.0);
    const auto batches = [&](const auto degree, const auto n_q_1d) {
      using Evaluator = VectorEvaluator<dim, decltype(degree), decltype(n_q_1d)>;
      Evaluator phi(d.matrix_free), phi_d(d.matrix_free);
      for (unsigned int batch = 0;
           batch < d.matrix_free.n_cell_batches() && sums.feasible;
           ++batch)
        sums.feasible = d.evaluate_batch(phi, phi_d, batch, need_gradient, sums);
    };
    dispatch_degree(d.disc.fe.degree, d.n_q_points_1d, batches);
    // Collective: every rank takes part, feasible or not.
    if (need_gradient)
      {
        d.gradient.compress(dealii::VectorOperation::add);
        copy_owned(*gradient, d.gradient);
      }
    d.add_linear_terms(u, need_gradient ? gradient : nullptr, sums);

    PotentialValue result;
    result.feasible    = sums.feasible;
    result.min_J       = sums.min_J;
    result.magnitude   = sums.magnitude;
    result.term_values = sums.term_values;
    for (const double v : sums.term_values)
      result.value += v;
    return result;
  }

  template <int dim>
  double
  MatrixFreeEnergy<dim>::max_feasible_step(const VectorType &u,
                                           const VectorType &dx,
                                           const double      limit) const
  {
    Data &d    = *data;
    double step = std::numeric_limits<double>::infinity();
    if (!d.elastic || !d.elastic->restricts_steps())
      return step;
    copy_owned(d.u, u);
    d.u.update_ghost_values();
    if (d.direction.size() == 0)
      d.matrix_free.initialize_dof_vector(d.direction);
    copy_owned(d.direction, dx);
    d.direction.update_ghost_values();
    const auto batches = [&](const auto degree, const auto n_q_1d) {
      using Evaluator = VectorEvaluator<dim, decltype(degree), decltype(n_q_1d)>;
      Evaluator phi(d.matrix_free), phi_dx(d.matrix_free);
      for (unsigned int batch = 0; batch < d.matrix_free.n_cell_batches(); ++batch)
        {
          phi.reinit(batch);
          phi.read_dof_values_plain(d.u);
          phi.evaluate(dealii::EvaluationFlags::gradients);
          phi_dx.reinit(batch);
          phi_dx.read_dof_values_plain(d.direction);
          phi_dx.evaluate(dealii::EvaluationFlags::gradients);
          const unsigned int n_lanes =
            d.matrix_free.n_active_entries_per_cell_batch(batch);
          for (const unsigned int q : phi.quadrature_point_indices())
            {
              const auto grad = phi.get_gradient(q), grad_dx = phi_dx.get_gradient(q);
              for (unsigned int lane = 0; lane < n_lanes; ++lane)
                {
                  if (d.models[batch][lane]->defined_for_inverted())
                    continue;
                  const dealii::Tensor<2, dim> F =
                    dealii::unit_symmetric_tensor<dim>() + lane_of<dim>(grad, lane);
                  step = std::min(step, step_to_zero_jacobian_below(
                                          F, lane_of<dim>(grad_dx, lane), limit));
                }
            }
        }
    };
    dispatch_degree(d.disc.fe.degree, d.n_q_points_1d, batches);
    return step;
  }

  template <int dim>
  std::string
  matrix_free_refusal(const IncrementalPotential<dim> &potential)
  {
    if (potential.has_global_terms())
      return "contact between surfaces couples dofs of different cells";
    return MatrixFreeEnergy<dim>::unsupported_reason(potential.discretization(),
                                                     potential.terms());
  }

  template class MatrixFreeEnergy<2>;
  template class MatrixFreeEnergy<3>;
  template std::string
  matrix_free_refusal(const IncrementalPotential<2> &);
  template std::string
  matrix_free_refusal(const IncrementalPotential<3> &);
} // namespace vbe
