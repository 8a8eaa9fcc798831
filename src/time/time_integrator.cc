#include <vbe/time/time_integrator.h>

#include <cmath>
#include <limits>

namespace vbe
{
  namespace
  {
    // Zeroes the constrained entries of an owned vector: boundary values
    // carry no time error, and hanging nodes follow their masters.
    void
    zero_constrained(const dealii::AffineConstraints<double> &constraints,
                     const dealii::IndexSet &owned, VectorType &x)
    {
      for (const auto i : owned)
        if (constraints.is_constrained(i))
          x[i] = 0.0;
      x.compress(dealii::VectorOperation::insert);
    }
  } // namespace

  template <int dim>
  TimeIntegrator<dim>::TimeIntegrator(
    const TimeParameters             &time,
    const std::string                &initial_guess_,
    const Discretization<dim>        &discretization,
    const IncrementalPotential<dim>  &potential_,
    std::shared_ptr<InertiaTerm<dim>> inertia_,
    const MassOperator<dim>          *mass_,
    Minimizer<dim>                   &minimizer_,
    const bool                        time_dependent_data_)
    : parameters(time)
    , initial_guess(initial_guess_)
    , disc(discretization)
    , potential(potential_)
    , inertia(std::move(inertia_))
    , mass(mass_)
    , minimizer(minimizer_)
    , time_dependent_data(time_dependent_data_)
    // Without inertia every scheme is the same sequence of equilibria.
    , integration(make_integration_scheme(
        inertia ? time.integrator : std::string("backward_euler")))
    , controller(time.error_tolerance, time.growth_factor)
    , dt(time.time_step)
  {
    disc.reinit_vector(state.u);
    disc.reinit_vector(state.v);
  }

  template <int dim>
  void
  TimeIntegrator<dim>::follow_time(
    std::vector<std::shared_ptr<TimeDependentTerm<dim>>> terms)
  {
    timed_terms = std::move(terms);
  }

  template <int dim>
  void
  TimeIntegrator<dim>::stop_at_multiples_of(const double interval)
  {
    stop_interval = interval;
  }

  template <int dim>
  void
  TimeIntegrator<dim>::set_initial_state(const VectorType &u0,
                                         const VectorType &v0)
  {
    state      = TimeHistory();
    state.u    = u0;
    state.v    = v0;
    state.time = 0.0;
    if (inertia && integration->needs_initial_acceleration())
      {
        disc.reinit_vector(state.acceleration);
        compute_acceleration(state.u, 0.0, state.acceleration);
        state.acceleration_time = 0.0;
        state.has_acceleration  = true;
      }
  }

  template <int dim>
  void
  TimeIntegrator<dim>::restore_state(const TimeHistory &history,
                                     const double       next_time_step,
                                     const double       previous_error_ratio)
  {
    state = history;
    dt    = next_time_step;
    controller.restore(previous_error_ratio);
  }

  template <int dim>
  bool
  TimeIntegrator<dim>::finished() const
  {
    // A relative slack, so that round-off in t does not add a tiny step.
    return state.time >= parameters.end_time * (1.0 - 1e-12);
  }

  template <int dim>
  void
  TimeIntegrator<dim>::compute_acceleration(const VectorType &x,
                                            const double      t,
                                            VectorType       &a) const
  {
    for (const auto &term : timed_terms)
      {
        term->set_time(t);
        term->begin_step(x, parameters.time_step);
      }
    // An infinite step removes the inertia: the gradient is -f(x).
    inertia->set_step(std::numeric_limits<double>::infinity(), x);
    VectorType force;
    disc.reinit_vector(force);
    potential.evaluate(x, EvaluationLevel::gradient, &force);
    force *= -1.0;
    zero_constrained(disc.homogeneous_constraints, disc.owned_dofs, force);
    mass->solve(a, force);
    zero_constrained(disc.homogeneous_constraints, disc.owned_dofs, a);
  }

  template <int dim>
  double
  TimeIntegrator<dim>::attempt_length(bool &on_stop, double &stop) const
  {
    // Never step past the end time.
    double step = std::min(dt, parameters.end_time - state.time);
    on_stop     = false;
    stop        = parameters.end_time;
    if (stop_interval > 0)
      {
        const double next =
          (std::floor(state.time / stop_interval * (1.0 + 1e-12)) + 1.0) *
          stop_interval;
        if (next < parameters.end_time * (1.0 - 1e-12))
          stop = next;
      }
    const double target = std::min(stop, parameters.end_time);
    if (stop < parameters.end_time && stop - state.time <= dt * (1 + 1e-12))
      {
        on_stop = true;
        return stop - state.time;
      }
    // Adaptive: two equal steps rather than a full one and a sliver
    // before a stop (never longer than dt, so a rejection shrinks it).
    if (parameters.adaptive && target - state.time < 2.0 * dt &&
        target - state.time > dt)
      step = 0.5 * (target - state.time);
    return step;
  }

  template <int dim>
  void
  TimeIntegrator<dim>::apply_unknown_boundary_values(const double t_new,
                                                     VectorType  &y) const
  {
    const double theta = active->unknown_fraction();
    if (theta == 1.0)
      {
        disc.apply_boundary_values(t_new, y);
        return;
      }
    // (1 - theta) x_n + theta g(t_{n+1}) on the Dirichlet dofs: the end
    // state then carries exactly g(t_{n+1}).
    VectorType end = state.u;
    disc.apply_boundary_values(t_new, end);
    const auto &constraints = disc.homogeneous_constraints;
    for (const auto i : disc.owned_dofs)
      if (constraints.is_constrained(i) &&
          constraints.get_constraint_entries(i)->empty())
        y[i] = (1.0 - theta) * state.u[i] + theta * end[i];
    y.compress(dealii::VectorOperation::insert);
  }

  template <int dim>
  void
  TimeIntegrator<dim>::begin_attempt(const double t_new,
                                     const double step,
                                     VectorType  &predictor)
  {
    const double theta = active->unknown_fraction();
    const double t_unknown =
      theta == 1.0 ? t_new : state.time + theta * (t_new - state.time);
    for (const auto &term : timed_terms)
      {
        term->set_time(t_unknown);
        term->begin_step(state.u, theta * step);
      }
    predictor = state.u;
    if (inertia)
      {
        const double h = active->inertial_predictor(state, step, predictor);
        inertia->set_step(h, predictor);
      }
    apply_unknown_boundary_values(t_new, predictor);
  }

  template <int dim>
  void
  TimeIntegrator<dim>::choose_initial_guess(const double      t_new,
                                            const VectorType &predictor,
                                            VectorType       &x,
                                            StepReport       &report) const
  {
    x = state.u;
    apply_unknown_boundary_values(t_new, x);
    for (const auto &term : timed_terms)
      term->make_admissible(x);
    report.potential_start     = potential.value(x);
    report.potential_predictor = inertia ? potential.value(predictor) :
                                           report.potential_start;
    report.initial_guess = "previous";
    const auto reachable = [&]() {
      for (const auto &term : timed_terms)
        if (!term->admits_guess(x, predictor))
          return false;
      return true;
    };
    if (inertia && initial_guess == "predictor" &&
        std::isfinite(report.potential_predictor) && reachable())
      {
        x                    = predictor;
        report.initial_guess = "predictor";
      }
  }

  template <int dim>
  void
  TimeIntegrator<dim>::keep_acceleration_sample(TimeHistory &next,
                                                const double step) const
  {
    // A fallback step's equation holds M^{-1} f(x_{n+1}) = (v_{n+1} -
    // v_n) / dt: the sample the scheme's next error estimate differences.
    if (!state.has_acceleration)
      return;
    next.acceleration = next.v;
    next.acceleration -= state.v;
    next.acceleration /= step;
    next.acceleration_time = next.time;
  }

  template <int dim>
  std::string
  TimeIntegrator<dim>::boundary_motion_failure(const double t_new) const
  {
    if (!time_dependent_data)
      return "";
    VectorType start = state.u;
    apply_unknown_boundary_values(t_new, start);
    for (const auto &term : timed_terms)
      if (!term->admits_boundary_motion(state.u, start))
        return "the prescribed motion of this step crosses a contact "
               "surface (CCD from x_n)";
    return "";
  }

  template <int dim>
  std::string
  TimeIntegrator<dim>::end_state_failure(const VectorType  &y,
                                         const TimeHistory &next) const
  {
    if (active->unknown_fraction() == 1.0)
      return "";
    // x_{n+1} = 2 z - x_n extrapolates past the minimizer's z: the segment
    // from z to it must stay feasible (J > 0, no crossing by CCD) with the
    // data of the attempt. A smaller dt brings x_{n+1} back towards z.
    VectorType dx = next.u;
    dx -= y;
    if (potential.max_feasible_step(y, dx, 1.0) <= 1.0)
      return "the end state 2 z - x_n leaves the feasible set (inverts an "
             "element or crosses a contact surface)";
    return "";
  }

  template <int dim>
  double
  TimeIntegrator<dim>::error_estimate(const TimeHistory &next,
                                      const double       step,
                                      unsigned int      &k) const
  {
    if (!inertia)
      return std::numeric_limits<double>::quiet_NaN();
    VectorType error;
    disc.reinit_vector(error);
    k = active->local_error(state, next, step, error);
    zero_constrained(disc.homogeneous_constraints, disc.owned_dofs, error);
    return error.linfty_norm();
  }

  template <int dim>
  void
  TimeIntegrator<dim>::accept(TimeHistory       &next,
                              const double       step,
                              const double       error,
                              const unsigned int k,
                              StepReport        &report)
  {
    state = std::move(next);
    // The midpoint evaluated its terms at t_n + dt/2: the state they are
    // measured at (statistics, output) is at t_{n+1}.
    if (active->unknown_fraction() != 1.0)
      for (const auto &term : timed_terms)
        term->set_time(state.time);
    report.accepted       = true;
    report.time           = state.time;
    report.time_step      = step;
    report.error_estimate = error;
    if (parameters.adaptive)
      {
        // A step shortened to land on a stop says nothing against the dt
        // the controller had planned: it goes on from the larger of the two.
        const double planned = dt;
        dt = controller.after_accepted(step, error, k);
        if (step < planned && report.rejections == 0 && report.retries == 0)
          dt = std::max(dt, planned);
        if (parameters.maximum_time_step > 0)
          dt = std::min(dt, parameters.maximum_time_step);
      }
    else
      dt = std::min(parameters.time_step, dt * parameters.growth_factor);
  }

  template <int dim>
  bool
  TimeIntegrator<dim>::retry_is_useful(const StepReport &report) const
  {
    // A static problem whose data do not depend on t is the same
    // minimization at any dt: retrying it would only repeat the failure.
    // Nor does a smaller dt repair an infeasible x_n when nothing moves
    // the boundary.
    return (inertia || time_dependent_data) &&
           !(report.minimizer.infeasible_start &&
             report.initial_guess == "previous" && !time_dependent_data);
  }

  template <int dim>
  void
  TimeIntegrator<dim>::record_attempt(const double       step,
                                      const std::string &why,
                                      StepReport        &report) const
  {
    report.failures.push_back("dt = " + std::to_string(step) + ": " + why);
    report.failed_iterations += report.minimizer.iterations;
    report.failed_attempts.push_back(report.minimizer);
  }

  template <int dim>
  typename TimeIntegrator<dim>::Outcome
  TimeIntegrator<dim>::settle(const VectorType &x,
                              const double      t_new,
                              const double      step,
                              const bool        on_stop,
                              StepReport       &report,
                              std::string      &failure)
  {
    TimeHistory next = state;
    if (inertia)
      active->advance(state, x, step, next);
    else
      next.u = x; // no motion to integrate
    next.time = t_new;
    failure   = end_state_failure(x, next);
    if (!failure.empty())
      {
        if (active->fallback() == nullptr)
          return Outcome::failed;
        // The scheme's end state is out of reach (the midpoint's
        // extrapolation into a stiff contact): the same dt as the
        // fallback's step, which lands on its unknown.
        record_attempt(step, failure + "; taken as a " +
                               active->fallback()->name() + " step",
                       report);
        report.fallback = true;
        active          = active->fallback();
        return Outcome::again;
      }
    if (active != integration.get())
      keep_acceleration_sample(next, step);
    unsigned int k     = 1;
    const double error = error_estimate(next, step, k);
    const bool   can_shrink =
      step * 0.2 >= parameters.minimum_time_step * (1.0 - 1e-12);
    if (!parameters.adaptive || controller.accepts(error) || !can_shrink)
      {
        ended_on_stop = on_stop;
        accept(next, step, error, k, report);
        return Outcome::accepted;
      }
    // Too large an error: not a failure, a smaller step.
    record_attempt(step, "local error estimate " + std::to_string(error) +
                           " m above the tolerance", report);
    ++report.rejections;
    dt = std::max(controller.after_rejected(step, error, k),
                  parameters.minimum_time_step);
    return Outcome::again;
  }

  template <int dim>
  StepReport
  TimeIntegrator<dim>::advance()
  {
    StepReport report;
    VectorType x, predictor;
    disc.reinit_vector(x);
    disc.reinit_vector(predictor);

    active = integration.get();
    for (;;)
      {
        bool         on_stop = false;
        double       stop    = 0.0;
        const double step    = attempt_length(on_stop, stop);
        const double t_new   = on_stop ? stop : state.time + step;
        begin_attempt(t_new, step, predictor);
        choose_initial_guess(t_new, predictor, x, report);

        std::string failure = boundary_motion_failure(t_new);
        report.minimizer    = MinimizerReport();
        if (failure.empty())
          {
            report.minimizer = minimizer.minimize(
              potential, x, active->unknown_fraction() * step);
            failure = report.minimizer.reason;
          }
        if (report.minimizer.converged)
          {
            const Outcome outcome =
              settle(x, t_new, step, on_stop, report, failure);
            if (outcome == Outcome::accepted)
              return report;
            if (outcome == Outcome::again)
              continue;
          }

        record_attempt(step, failure, report);
        if (!retry_is_useful(report) ||
            step * 0.5 < parameters.minimum_time_step * (1.0 - 1e-12))
          {
            report.minimizer.converged = false;
            report.minimizer.reason    = failure;
            report.time                = t_new;
            report.time_step           = step;
            return report;
          }
        dt = step * 0.5;
        ++report.retries;
      }
  }

  template class TimeIntegrator<2>;
  template class TimeIntegrator<3>;
} // namespace vbe
