#include <vbe/time/integration_scheme.h>

#include <cmath>

// Implicit Newmark, beta = 1/4, gamma = 1/2 (average acceleration):
//   x_{n+1} = x_n + dt v_n + dt^2 ((1/2 - beta) a_n + beta a_{n+1}),
//   v_{n+1} = v_n + dt ((1 - gamma) a_n + gamma a_{n+1}),  M a = f(x),
// so x - x_tilde = beta dt^2 a_{n+1}: h = sqrt(beta) dt and
// x_tilde = x_n + dt v_n + dt^2 (1/2 - beta) a_n. It needs a_0.
// Local error (beta - 1/6) dt^2 (a_{n+1} - a_n) (Zienkiewicz and Xie).

namespace vbe
{
  namespace
  {
    constexpr double beta  = 0.25;
    constexpr double gamma = 0.5;

    class Newmark : public IntegrationScheme
    {
    public:
      std::string
      name() const override
      {
        return "newmark";
      }

      unsigned int
      order() const override
      {
        return 2;
      }

      bool
      needs_initial_acceleration() const override
      {
        return true;
      }

      double
      inertial_predictor(const TimeHistory &history,
                         const double       dt,
                         VectorType        &x_tilde) const override
      {
        x_tilde = history.u;
        x_tilde.add(dt, history.v, dt * dt * (0.5 - beta),
                    history.acceleration);
        return std::sqrt(beta) * dt;
      }

      void
      advance(const TimeHistory &history,
              const VectorType  &y,
              const double       dt,
              TimeHistory       &next) const override
      {
        inertial_predictor(history, dt, next.acceleration);
        next.acceleration.sadd(-1.0 / (beta * dt * dt), 1.0 / (beta * dt * dt),
                               y); // (y - x_tilde) / (beta dt^2)
        next.v = history.v;
        next.v.add(dt * (1.0 - gamma), history.acceleration, dt * gamma,
                   next.acceleration);
        next.u                  = y;
        next.acceleration_time  = history.time + dt;
        next.has_acceleration   = true;
        next.previous_time_step = dt;
      }

      unsigned int
      local_error(const TimeHistory &before,
                  const TimeHistory &after,
                  const double       dt,
                  VectorType        &error) const override
      {
        error = after.acceleration;
        error -= before.acceleration;
        error *= (beta - 1.0 / 6.0) * dt * dt;
        return 3;
      }
    };
  } // namespace

  std::unique_ptr<IntegrationScheme>
  make_newmark()
  {
    return std::make_unique<Newmark>();
  }
} // namespace vbe
