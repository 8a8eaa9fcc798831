#include <vbe/time/time_integrator.h>

#include <cmath>
#include <limits>

namespace vbe
{
  template <int dim>
  TimeIntegrator<dim>::TimeIntegrator(
    const TimeParameters             &time,
    const std::string                &initial_guess_,
    const Discretization<dim>        &discretization,
    const IncrementalPotential<dim>  &potential_,
    std::shared_ptr<InertiaTerm<dim>> inertia_,
    Minimizer<dim>                   &minimizer_,
    const bool                        time_dependent_data_)
    : parameters(time)
    , initial_guess(initial_guess_)
    , disc(discretization)
    , potential(potential_)
    , inertia(std::move(inertia_))
    , minimizer(minimizer_)
    , time_dependent_data(time_dependent_data_)
    , dt(time.time_step)
  {
    disc.reinit_vector(u);
    disc.reinit_vector(v);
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
  TimeIntegrator<dim>::set_initial_state(const VectorType &u0,
                                         const VectorType &v0)
  {
    u            = u0;
    v            = v0;
    current_time = 0.0;
  }

  template <int dim>
  void
  TimeIntegrator<dim>::restore_state(const VectorType &u_n,
                                     const VectorType &v_n,
                                     const double      t_n,
                                     const double      next_time_step)
  {
    u            = u_n;
    v            = v_n;
    current_time = t_n;
    dt           = next_time_step;
  }

  template <int dim>
  bool
  TimeIntegrator<dim>::finished() const
  {
    // A relative slack, so that round-off in t does not add a tiny step.
    return current_time >= parameters.end_time * (1.0 - 1e-12);
  }

  template <int dim>
  void
  TimeIntegrator<dim>::begin_attempt(const double t_new,
                                     const double step,
                                     VectorType  &predictor)
  {
    for (const auto &term : timed_terms)
      {
        term->set_time(t_new);
        term->begin_step(u, step);
      }
    predictor = u;
    if (inertia)
      {
        predictor.add(step, v);
        inertia->set_step(step, predictor);
      }
    disc.apply_boundary_values(t_new, predictor);
  }

  template <int dim>
  void
  TimeIntegrator<dim>::choose_initial_guess(const double      t_new,
                                            const VectorType &predictor,
                                            VectorType       &x,
                                            StepReport       &report) const
  {
    x = u;
    disc.apply_boundary_values(t_new, x);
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
  TimeIntegrator<dim>::accept(const VectorType &x,
                              const double      t_new,
                              const double      step,
                              StepReport       &report)
  {
    if (inertia)
      {
        v = x;
        v -= u;
        v /= step;
      }
    u                = x;
    current_time     = t_new;
    report.accepted  = true;
    report.time      = t_new;
    report.time_step = step;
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
  StepReport
  TimeIntegrator<dim>::advance()
  {
    StepReport report;
    VectorType x, predictor;
    disc.reinit_vector(x);
    disc.reinit_vector(predictor);

    for (;;)
      {
        // Never step past the end time.
        const double step = std::min(dt, parameters.end_time - current_time);
        const double t_new = current_time + step;
        begin_attempt(t_new, step, predictor);
        choose_initial_guess(t_new, predictor, x, report);

        report.minimizer = minimizer.minimize(potential, x, step);
        if (report.minimizer.converged)
          {
            accept(x, t_new, step, report);
            return report;
          }

        report.failures.push_back("dt = " + std::to_string(step) + ": " +
                                  report.minimizer.reason);
        report.failed_iterations += report.minimizer.iterations;
        report.failed_attempts.push_back(report.minimizer);
        if (!retry_is_useful(report) ||
            step * 0.5 < parameters.minimum_time_step * (1.0 - 1e-12))
          {
            report.time      = t_new;
            report.time_step = step;
            return report;
          }
        dt = step * 0.5;
        ++report.retries;
      }
  }

  template class TimeIntegrator<2>;
  template class TimeIntegrator<3>;
} // namespace vbe
