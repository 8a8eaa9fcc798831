#pragma once

#include <vbe/energy/incremental_potential.h>
#include <vbe/energy/inertia_term.h>
#include <vbe/energy/mass_operator.h>
#include <vbe/energy/time_dependent_term.h>
#include <vbe/solvers/nonlinear/minimizer.h>
#include <vbe/time/integration_scheme.h>
#include <vbe/time/step_size_controller.h>
#include <vbe/time/time_history.h>
#include <vbe/time/time_parameters.h>

#include <limits>
#include <memory>
#include <optional>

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
    /** Attempts redone because their error estimate was above the
     * tolerance (Adaptive), counted apart from the retries. */
    unsigned int    rejections = 0;
    /** The accepted step's local error estimate, max over the free dofs
     * (m); NaN without inertia. */
    double          error_estimate = std::numeric_limits<double>::quiet_NaN();
    /** Whether the step was taken by the scheme's fallback (the midpoint:
     * a backward Euler step where its end state was out of reach). */
    bool            fallback = false;
    MinimizerReport minimizer;
    double          potential_start     = 0.0; // E_n(x_n), boundary values set
    double          potential_predictor = 0.0; // E_n(chi_n); inf if infeasible
    std::string     initial_guess;             // what the minimizer started from
    std::vector<std::string> failures;         // reasons of the retries
    std::vector<MinimizerReport> failed_attempts; // their minimizer reports
  };

  /**
   * @brief The time loop: each step minimizes the incremental potential
   * of the scene's IntegrationScheme (backward Euler by default) over its
   * unknown, then advances the scheme's history. Without an inertia term
   * (quasi-static) it is a sequence of static minimizations. A step that
   * fails is retried with dt halved down to the minimum; dt grows back by
   * the growth factor after each success. With 'Adaptive', a PI
   * controller sets dt from the scheme's local error estimate and rejects
   * a step above the tolerance. Steps end exactly on the end time and on
   * the stop times (output times) they would pass.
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
                   const MassOperator<dim>             *mass,
                   Minimizer<dim>                      &minimizer,
                   bool time_dependent_data = true);

    /** Terms (loads, obstacles) the integrator moves to each attempt's
     * evaluation time before E_n is evaluated (the potential holds them
     * as const terms); each may then repair the start it is handed. */
    void
    follow_time(std::vector<std::shared_ptr<TimeDependentTerm<dim>>> terms);

    /** Steps end on every multiple of @p interval they would pass (the
     * output times); 0: only on the end time. */
    void
    stop_at_multiples_of(double interval);

    /** Sets x_0 and v_0 at t = 0, and a_0 = M^{-1} f(x_0) if the
     * scheme needs it. */
    void
    set_initial_state(const VectorType &u0, const VectorType &v0);

    /** Continues from a checkpoint: the history at t_n, the dt the next
     * step starts with and the controller's last error ratio. */
    void
    restore_state(const TimeHistory &history, double next_time_step,
                  double previous_error_ratio);

    /** The dt the next step starts with (grown back after retries, or the
     * controller's). */
    double
    next_time_step() const
    {
      return dt;
    }

    /** The controller's last error ratio (1 without 'Adaptive'). */
    double
    previous_error_ratio() const
    {
      return controller.previous_ratio();
    }

    /** Advances by one step (with retries), up to the end time. */
    StepReport
    advance();

    bool
    finished() const;

    /** Whether the last step ended on a stop time of
     * stop_at_multiples_of. */
    bool
    at_stop_time() const
    {
      return ended_on_stop;
    }

    double
    time() const
    {
      return state.time;
    }
    const VectorType &
    displacement() const
    {
      return state.u;
    }
    const VectorType &
    velocity() const
    {
      return state.v;
    }
    const TimeHistory &
    history() const
    {
      return state;
    }
    const IntegrationScheme &
    scheme() const
    {
      return *integration;
    }

  private:
    /** The length of the next attempt and whether it ends on a stop. */
    double
    attempt_length(bool &on_stop, double &stop) const;

    /** Moves the time-dependent terms to the attempt's evaluation time and
     * forms the scheme's predictor (with the unknown's boundary values). */
    void
    begin_attempt(double t_new, double step, VectorType &predictor);

    /** The unknown's boundary values for an attempt ending at @p t_new. */
    void
    apply_unknown_boundary_values(double t_new, VectorType &y) const;

    /** x_n with the boundary values at @p t_new, or the predictor if it
     * is wanted, finite and reachable; E at both goes into @p report. */
    void
    choose_initial_guess(double            t_new,
                         const VectorType &predictor,
                         VectorType       &x,
                         StepReport       &report) const;

    /** What became of a converged attempt. */
    enum class Outcome
    {
      accepted, // the step is taken
      again,    // redo it: a rejection by the error, or the fallback
      failed    // its end state is infeasible and there is no fallback
    };

    /** Turns a converged attempt's @p x into the step, a rejection or the
     * fallback; @p failure says why it failed (Outcome::failed). */
    Outcome
    settle(const VectorType &x, double t_new, double step, bool on_stop,
           StepReport &report, std::string &failure);

    /** Adds an attempt that was not taken (and why) to @p report. */
    void
    record_attempt(double step, const std::string &why,
                   StepReport &report) const;

    /** After a fallback step: the acceleration sample of the main
     * scheme's history from the fallback's velocities. */
    void
    keep_acceleration_sample(TimeHistory &next, double step) const;

    /** Why the attempt cannot start ("" if it can): the boundary
     * values' jump from x_n must not cross a contact surface. */
    std::string
    boundary_motion_failure(double t_new) const;

    /** Why the scheme's end state of a converged attempt cannot be
     * taken ("" if it can): the midpoint's x_{n+1} = 2 z - x_n must be
     * reachable from z within the terms' feasible set. */
    std::string
    end_state_failure(const VectorType &y, const TimeHistory &next) const;

    /** The local error estimate of @p next (max over the free dofs) and
     * its exponent k. */
    double
    error_estimate(const TimeHistory &next, double step,
                   unsigned int &k) const;

    /** @p next becomes the state: time and the next dt. */
    void
    accept(TimeHistory &next, double step, double error, unsigned int k,
           StepReport &report);

    /** Whether a smaller dt can change a failed attempt's problem. */
    bool
    retry_is_useful(const StepReport &report) const;

    /** a = M^{-1} f(x) at t, from the gradient without inertia. */
    void
    compute_acceleration(const VectorType &x, double t, VectorType &a) const;

    TimeParameters                      parameters;
    std::string                         initial_guess;
    const Discretization<dim>          &disc;
    const IncrementalPotential<dim>    &potential;
    std::shared_ptr<InertiaTerm<dim>>   inertia;
    const MassOperator<dim>            *mass;
    std::vector<std::shared_ptr<TimeDependentTerm<dim>>> timed_terms;
    Minimizer<dim>                     &minimizer;
    bool                                time_dependent_data;
    std::unique_ptr<IntegrationScheme>  integration;
    /** The scheme of the current attempt: integration, or its fallback. */
    const IntegrationScheme            *active = nullptr;
    StepSizeController                  controller;
    double                              stop_interval = 0.0;
    bool                                ended_on_stop = false;
    double                              dt;
    TimeHistory                         state;
  };
} // namespace vbe
