#pragma once

#include <vbe/energy/incremental_potential.h>
#include <vbe/energy/time_dependent_term.h>
#include <vbe/energy/inertia_term.h>
#include <vbe/solvers/nonlinear/minimizer.h>
#include <vbe/time/time_parameters.h>

#include <memory>

namespace vbe
{
  /** One accepted step (or the final failure) of the integrator. */
  struct StepReport
  {
    bool            accepted  = false;
    double          time      = 0.0; // t_{n+1}
    double          time_step = 0.0; // dt of the accepted attempt
    unsigned int    retries   = 0;   // attempts with halved dt before it
    unsigned int    failed_iterations = 0; // iterations spent in retries
    MinimizerReport minimizer;
    double          potential_start     = 0.0; // E_n(x_n), boundary values set
    double          potential_predictor = 0.0; // E_n(chi_n); inf if infeasible
    std::string     initial_guess;             // what the minimizer started from
    std::vector<std::string> failures;         // reasons of the retries
    std::vector<MinimizerReport> failed_attempts; // their minimizer reports
  };

  /**
   * @brief Variational backward Euler: x_{n+1} = argmin E_n, with
   * chi_n = x_n + dt v_n and v_{n+1} = (x_{n+1} - x_n) / dt. Without an
   * inertia term (quasi-static) it is a sequence of static minimizations.
   * A step that fails is retried with dt halved down to the minimum; dt
   * grows back by the growth factor after each success.
   */
  template <int dim>
  class TimeIntegrator
  {
  public:
    TimeIntegrator(const TimeParameters               &time,
                   const std::string                  &initial_guess,
                   const Discretization<dim>           &discretization,
                   const IncrementalPotential<dim>     &potential,
                   std::shared_ptr<InertiaTerm<dim>>    inertia,
                   Minimizer<dim>                      &minimizer,
                   bool time_dependent_data = true);

    /** Terms (loads, obstacles) the integrator moves to each attempt's
     * t_{n+1} before E_n is evaluated (the potential holds them as const
     * terms); each may then repair the start it is handed. */
    void
    follow_time(std::vector<std::shared_ptr<TimeDependentTerm<dim>>> terms);

    /** Sets x_0 and v_0 (owned vectors) at t = 0. */
    void
    set_initial_state(const VectorType &u0, const VectorType &v0);

    /** Continues from a checkpoint: x_n, v_n, t_n and the dt the next
     * step starts with. */
    void
    restore_state(const VectorType &u_n, const VectorType &v_n, double t_n,
                  double next_time_step);

    /** The dt the next step starts with (grown back after retries). */
    double
    next_time_step() const
    {
      return dt;
    }

    /** Advances by one step (with retries), up to the end time. */
    StepReport
    advance();

    bool
    finished() const;

    double
    time() const
    {
      return current_time;
    }
    const VectorType &
    displacement() const
    {
      return u;
    }
    const VectorType &
    velocity() const
    {
      return v;
    }

  private:
    /** Moves the time-dependent terms to @p t_new and forms the predictor
     * x_n + dt v_n (with its boundary values) for an attempt of @p step. */
    void
    begin_attempt(double t_new, double step, VectorType &predictor);

    /** x_n with the boundary values at @p t_new, or the predictor if it
     * is wanted, finite and reachable; E at both goes into @p report. */
    void
    choose_initial_guess(double            t_new,
                         const VectorType &predictor,
                         VectorType       &x,
                         StepReport       &report) const;

    /** x becomes x_{n+1}: velocity, time and the next dt. */
    void
    accept(const VectorType &x, double t_new, double step, StepReport &report);

    /** Whether a smaller dt can change a failed attempt's problem. */
    bool
    retry_is_useful(const StepReport &report) const;

    TimeParameters                    parameters;
    std::string                       initial_guess;
    const Discretization<dim>        &disc;
    const IncrementalPotential<dim>  &potential;
    std::shared_ptr<InertiaTerm<dim>> inertia;
    std::vector<std::shared_ptr<TimeDependentTerm<dim>>> timed_terms;
    Minimizer<dim>                   &minimizer;
    bool                              time_dependent_data;
    double                            current_time = 0.0;
    double                            dt;
    VectorType                        u, v;
  };
} // namespace vbe
