#pragma once

#include <vbe/time/time_history.h>

#include <memory>
#include <string>
#include <vector>

namespace vbe
{
  /**
   * @brief One time integrator as an incremental potential. Each step
   * minimizes
   *   E(y) = W(y) + 1/(2 h^2) (y - x_tilde)^T M (y - x_tilde) - loads(y)
   * over the scheme's unknown y, which lies at t_n + theta dt (theta = 1:
   * y = x_{n+1}; the midpoint: theta = 1/2), with the scheme's own
   * x_tilde and h = sqrt(c) dt; the scheme then turns y into x_{n+1},
   * v_{n+1} and its history. Derivations: doc/integrators.md. The time
   * loop (TimeIntegrator) sees only this interface: a new scheme is one
   * file and one line of the registry (integration_scheme.cc).
   */
  class IntegrationScheme
  {
  public:
    virtual ~IntegrationScheme() = default;

    virtual std::string
    name() const = 0;

    /** Order of the global error in dt. */
    virtual unsigned int
    order() const = 0;

    /** Whether the scheme needs a_0 = M^{-1} f(x_0) at t = 0. */
    virtual bool
    needs_initial_acceleration() const
    {
      return false;
    }

    /** Whether it keeps x_{n-1}, v_{n-1} (checkpointed with it). */
    virtual bool
    keeps_previous_state() const
    {
      return false;
    }

    /** theta: loads, obstacles and friction are evaluated at t_n + theta
     * dt, where the unknown lies; its boundary values are
     * (1 - theta) x_n + theta g(t_{n+1}). */
    virtual double
    unknown_fraction() const
    {
      return 1.0;
    }

    /** The scheme that takes a step whose end state this one cannot
     * reach feasibly (none by default: the unknown is the end state). */
    virtual const IntegrationScheme *
    fallback() const
    {
      return nullptr;
    }

    /** Forms x_tilde (without boundary values) and returns h. */
    virtual double
    inertial_predictor(const TimeHistory &history,
                       double             dt,
                       VectorType        &x_tilde) const = 0;

    /** @p next (a copy of @p history) becomes the history at t_n + dt
     * from the minimizer's unknown @p y; next.time is set by the caller. */
    virtual void
    advance(const TimeHistory &history,
            const VectorType  &y,
            double             dt,
            TimeHistory       &next) const = 0;

    /** A local error estimate of x_{n+1} (a displacement, into @p error)
     * of the step from @p before to @p after; returns the exponent k of
     * error ~ dt^k that the step-size controller uses. */
    virtual unsigned int
    local_error(const TimeHistory &before,
                const TimeHistory &after,
                double             dt,
                VectorType        &error) const = 0;
  };

  /** The registry's names, '|'-separated (the parameter's pattern). */
  std::string
  integration_scheme_names();

  /** A one-line description of each registered scheme. */
  std::string
  integration_scheme_descriptions();

  /** The scheme named @p name (one of integration_scheme_names()). */
  std::unique_ptr<IntegrationScheme>
  make_integration_scheme(const std::string &name);

  /** The schemes of the registry, each in its own file under src/time. */
  std::unique_ptr<IntegrationScheme>
  make_backward_euler();
  std::unique_ptr<IntegrationScheme>
  make_bdf2();
  std::unique_ptr<IntegrationScheme>
  make_newmark();
  std::unique_ptr<IntegrationScheme>
  make_implicit_midpoint();
} // namespace vbe

namespace vbe
{
  /** The vectors of @p history that a checkpoint of @p scheme carries, in
   * their order: x_n, v_n, then x_{n-1}, v_{n-1} and the acceleration
   * where the scheme keeps them. */
  std::vector<VectorType *>
  checkpointed_vectors(const IntegrationScheme &scheme, TimeHistory &history);
  std::vector<const VectorType *>
  checkpointed_vectors(const IntegrationScheme &scheme,
                       const TimeHistory       &history);
} // namespace vbe
