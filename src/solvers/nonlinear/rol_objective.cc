#include <vbe/solvers/nonlinear/rol_objective.h>

#include <deal.II/base/mpi.h>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace vbe
{
  namespace
  {
    constexpr double infinity = std::numeric_limits<double>::infinity();

    const VectorType &
    vector_of(const ROL::Vector<double> &x)
    {
      return *Teuchos::dyn_cast<const dealii::Rol::VectorAdaptor<VectorType>>(x)
                .getVector();
    }

    VectorType &
    vector_of(ROL::Vector<double> &x)
    {
      return *Teuchos::dyn_cast<dealii::Rol::VectorAdaptor<VectorType>>(x)
                .getVector();
    }
  } // namespace

  Teuchos::RCP<ROL::Vector<double>>
  RolVector::clone() const
  {
    return Teuchos::rcp(
      new RolVector(Teuchos::rcp(new VectorType(*this->getVector()))));
  }

  double
  RolVector::reduce(const ROL::Elementwise::ReductionOp<double> &op) const
  {
    const double local = Base::reduce(op);
    const MPI_Comm comm = this->getVector()->get_mpi_communicator();
    switch (op.reductionType())
      {
        case ROL::Elementwise::REDUCE_MIN:
          return dealii::Utilities::MPI::min(local, comm);
        case ROL::Elementwise::REDUCE_MAX:
          return dealii::Utilities::MPI::max(local, comm);
        case ROL::Elementwise::REDUCE_SUM:
          return dealii::Utilities::MPI::sum(local, comm);
        default:
          throw std::logic_error("ROL asked for a logical reduction of "
                                 "a displacement vector");
      }
  }

  template <int dim>
  PotentialObjective<dim>::PotentialObjective(
    const Setup          &setup,
    const VectorType     &start,
    const PotentialValue &start_value,
    const VectorType     &start_gradient,
    const double          scale)
    : s(setup)
    , disc(setup.potential->discretization())
    , start(start)
    , start_energy(start_value.value)
    , scale(scale)
  {
    for (VectorType *v : {&accepted, &cached_point, &cached_gradient,
                          &hessian_point, &solver_point, &work, &trial})
      disc.reinit_vector(*v);
    accepted         = start;
    cached_point     = start;
    cached_gradient  = start_gradient;
    cached_gradient /= scale;
    cached_value     = 0.0;
    cached_magnitude = start_value.magnitude / scale;
    cache_valid      = true;
    for (const auto &line : disc.homogeneous_constraints.get_lines())
      if (disc.owned_dofs.is_element(line.index))
        constrained.push_back(line.index);
  }

  template <int dim>
  double
  PotentialObjective<dim>::value(const ROL::Vector<double> &x, double &)
  {
    displacement_of(x, trial);
    if (!cached_at(trial))
      evaluate_at(trial);
    return cached_value;
  }

  template <int dim>
  void
  PotentialObjective<dim>::gradient(ROL::Vector<double>       &g,
                                    const ROL::Vector<double> &x,
                                    double &)
  {
    displacement_of(x, trial);
    if (!cached_at(trial))
      evaluate_at(trial);
    vector_of(g) = cached_gradient;
  }

  template <int dim>
  void
  PotentialObjective<dim>::hessVec(ROL::Vector<double>       &hv,
                                   const ROL::Vector<double> &v,
                                   const ROL::Vector<double> &x,
                                   double &)
  {
    displacement_of(x, trial);
    assemble_hessian(trial);
    work = vector_of(v);
    zero_constrained(work);
    VectorType &out = vector_of(hv);
    s.hessian->vmult(out, work);
    zero_constrained(out);
    out /= scale;
    ++counts.hessian_products;
    ++products_since_setup;
  }

  template <int dim>
  void
  PotentialObjective<dim>::invHessVec(ROL::Vector<double>       &hv,
                                      const ROL::Vector<double> &v,
                                      const ROL::Vector<double> &x,
                                      double &)
  {
    apply_inverse(hv, v, x, false);
  }

  template <int dim>
  void
  PotentialObjective<dim>::precond(ROL::Vector<double>       &pv,
                                   const ROL::Vector<double> &v,
                                   const ROL::Vector<double> &x,
                                   double &)
  {
    apply_inverse(pv, v, x, true);
  }

  template <int dim>
  void
  PotentialObjective<dim>::update(const ROL::Vector<double> &x,
                                  ROL::UpdateType            type,
                                  int)
  {
    if (type == ROL::UpdateType::Initial)
      displacement_of(x, accepted);
    if (type == ROL::UpdateType::Initial && cached_at(accepted))
      accepted_magnitude = cached_magnitude;
    if (type != ROL::UpdateType::Accept)
      return;
    displacement_of(x, trial);
    work = trial;
    work -= accepted;
    last_step = work.linfty_norm();
    accepted  = trial;
    ++counts.accepted_steps;
    IterationRecord record;
    record.iteration = counts.accepted_steps;
    record.max_step    = last_step;
    record.step_length = 1.0; // the line search's alpha: see set_step_length
    record.direction   = s.method;
    const unsigned int linear_work =
      counts.hessian_products + counts.solver_iterations;
    record.linear_iterations = linear_work - linear_work_at_accept;
    linear_work_at_accept    = linear_work;
    if (cached_at(trial))
      {
        accepted_magnitude   = cached_magnitude;
        record.energy_noise  = scale * accepted_noise();
        record.energy        = start_energy + scale * cached_value;
        record.gradient_norm = scale * cached_gradient.l2_norm();
      }
    history.push_back(record);
  }

  template <int dim>
  bool
  PotentialObjective<dim>::gradient_at(const VectorType &point,
                                       PotentialValue   &value,
                                       VectorType       &gradient)
  {
    if (!cached_at(point) || !std::isfinite(cached_value))
      return false;
    value.value     = start_energy + scale * cached_value;
    value.feasible  = true;
    value.magnitude = scale * cached_magnitude;
    gradient        = cached_gradient;
    gradient *= scale;
    return true;
  }

  template <int dim>
  void
  PotentialObjective<dim>::displacement_of(const ROL::Vector<double> &x,
                                           VectorType                &out)
  {
    out = vector_of(x);
    out -= start;
    disc.homogeneous_constraints.distribute(out);
    out += start;
  }

  template <int dim>
  void
  PotentialObjective<dim>::zero_constrained(VectorType &v) const
  {
    for (const auto i : constrained)
      v[i] = 0.0;
    v.compress(dealii::VectorOperation::insert);
  }

  template <int dim>
  bool
  PotentialObjective<dim>::cached_at(const VectorType &point)
  {
    return cache_valid && same(point, cached_point);
  }

  // Value and gradient together: a trial point is usually accepted, and
  // its gradient is asked for next.
  template <int dim>
  void
  PotentialObjective<dim>::evaluate_at(const VectorType &point)
  {
    cached_point = point;
    cache_valid  = true;
    // Feasible along the whole segment from the accepted iterate, as
    // the other backends' steps are: no jump across J = 0 or through
    // an obstacle between two feasible ends.
    work = point;
    work -= accepted;
    if (work.linfty_norm() > 0)
      {
        auto scope = time_section(s.timer, "line search");
        if (s.potential->max_feasible_step(accepted, work, 1.0) <= 1.0)
          return refuse();
      }
    PotentialValue v;
    {
      auto scope = time_section(s.timer, "assembly");
      v = s.potential->evaluate(point, EvaluationLevel::gradient,
                                &cached_gradient);
    }
    ++counts.energy_evaluations;
    if (!v.feasible || !std::isfinite(v.value) ||
        !std::isfinite(cached_gradient.l2_norm()))
      return refuse();
    cached_value     = (v.value - start_energy) / scale;
    cached_magnitude = v.magnitude / scale;
    cached_gradient /= scale;
  }

  template <int dim>
  void
  PotentialObjective<dim>::refuse()
  {
    ++counts.infeasible_trials;
    cached_value    = infinity;
    cached_gradient = std::numeric_limits<double>::quiet_NaN();
  }

  template <int dim>
  bool
  PotentialObjective<dim>::same(const VectorType &a, const VectorType &b)
  {
    work = a;
    work -= b;
    return work.linfty_norm() == 0.0;
  }

  template <int dim>
  void
  PotentialObjective<dim>::assemble_hessian(const VectorType &point)
  {
    if (hessian_ready && same(point, hessian_point))
      return;
    VectorType gradient;
    disc.reinit_vector(gradient);
    PotentialValue v;
    {
      auto scope = time_section(s.timer, "assembly");
      v = s.potential->evaluate(point, EvaluationLevel::hessian, &gradient,
                                s.hessian, s.projection);
    }
    ++counts.hessian_evaluations;
    if (!v.feasible)
      throw std::runtime_error("the Hessian was asked for at an "
                               "infeasible point");
    hessian_point = point;
    hessian_ready = true;
  }

  template <int dim>
  void
  PotentialObjective<dim>::set_up_solver(const VectorType &point)
  {
    if (solver_ready && same(point, solver_point))
      return;
    const MatrixType *matrix = s.hessian;
    if (projected)
      {
        if (!*s.solver_matrix_ready)
          {
            disc.reinit_matrix(*s.solver_matrix);
            *s.solver_matrix_ready = true;
          }
        VectorType gradient;
        disc.reinit_vector(gradient);
        auto scope = time_section(s.timer, "assembly");
        s.potential->evaluate(point, EvaluationLevel::hessian, &gradient,
                              s.solver_matrix,
                              HessianProjection::quadrature_point);
        ++counts.hessian_evaluations;
        matrix = s.solver_matrix;
      }
    else
      assemble_hessian(point);
    auto scope = time_section(s.timer, "linear setup");
    // ROL's CG iterations with the last preconditioner decide, as an
    // inner CG's would, whether a lagged AMG hierarchy is rebuilt.
    if (products_since_setup > 0)
      s.solver->report_outer_iterations(products_since_setup,
                                        s.krylov_tolerance);
    products_since_setup = 0;
    const LinearSolveReport r = s.solver->setup(*matrix);
    if (!r.success)
      throw std::runtime_error("linear solver setup failed (" + r.message +
                               ")");
    solver_point = point;
    solver_ready = true;
  }

  template <int dim>
  void
  PotentialObjective<dim>::apply_inverse(ROL::Vector<double>       &out,
                                         const ROL::Vector<double> &v,
                                         const ROL::Vector<double> &x,
                                         const bool                 one_cycle)
  {
    displacement_of(x, trial);
    set_up_solver(trial);
    work = vector_of(v);
    zero_constrained(work);
    VectorType       &result = vector_of(out);
    LinearSolveReport r;
    {
      auto scope = time_section(s.timer, "linear solve");
      r = one_cycle ? s.solver->apply_preconditioner(result, work) :
                      s.solver->solve(result, work);
    }
    if (!r.success)
      throw std::runtime_error("linear solve failed (" + r.message + ")");
    counts.solver_iterations += r.iterations;
    zero_constrained(result);
    // v^T M^-1 v <= 0: the inverse of an indefinite Hessian, which
    // ROL's CG cannot use (it returns a zero step, which ROL accepts)
    // and whose Newton step need not descend. From here on, this
    // minimization uses the projected Hessian for it.
    if (!projected && s.projection == HessianProjection::none &&
        !(work * result > 0))
      {
        projected    = true;
        solver_ready = false;
        ++counts.projected_fallbacks;
        return apply_inverse(out, v, x, one_cycle);
      }
    result *= scale;
  }

  template class PotentialObjective<2>;
  template class PotentialObjective<3>;
} // namespace vbe
