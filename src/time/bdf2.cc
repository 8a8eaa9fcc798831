#include <vbe/time/integration_scheme.h>

// Variable-step BDF2, started with one backward Euler step. With
// w = dt_n / dt_{n-1}, a0 = (1 + 2w) / (1 + w), a1 = -(1 + w),
// a2 = w^2 / (1 + w), the same formula for positions and velocities,
//   a0 x_{n+1} + a1 x_n + a2 x_{n-1} = dt v_{n+1},
//   a0 v_{n+1} + a1 v_n + a2 v_{n-1} = dt M^{-1} f(x_{n+1}),
// eliminates v_{n+1} into M (x - x_tilde) / h^2 = f(x) with h = dt / a0 and
//   x_tilde = -(a1 x_n + a2 x_{n-1}) / a0 - dt (a1 v_n + a2 v_{n-1}) / a0^2
// (w = 1: c = 4/9, x_tilde = 4/3 x_n - 1/3 x_{n-1} + 2/3 dt (4/3 v_n -
// 1/3 v_{n-1})). Local error (1 + w)^2 / (6 w (1 + 2w)) dt^3 x''' (2/9 at
// w = 1). Zero-stable for w < 1 + sqrt(2).

namespace vbe
{
  namespace
  {
    struct Coefficients
    {
      double a0, a1, a2, ratio;
    };

    Coefficients
    coefficients(const TimeHistory &history, const double dt)
    {
      const double w = dt / history.previous_time_step;
      return {(1.0 + 2.0 * w) / (1.0 + w), -(1.0 + w), w * w / (1.0 + w), w};
    }

    class Bdf2 : public IntegrationScheme
    {
    public:
      Bdf2()
        : start(make_backward_euler())
      {}

      std::string
      name() const override
      {
        return "bdf2";
      }

      unsigned int
      order() const override
      {
        return 2;
      }

      bool
      keeps_previous_state() const override
      {
        return true;
      }

      double
      inertial_predictor(const TimeHistory &history,
                         const double       dt,
                         VectorType        &x_tilde) const override
      {
        if (first_step(history))
          return start->inertial_predictor(history, dt, x_tilde);
        const Coefficients c = coefficients(history, dt);
        x_tilde              = history.u;
        x_tilde *= -c.a1 / c.a0;
        x_tilde.add(-c.a2 / c.a0, history.u_previous,
                    -dt * c.a1 / (c.a0 * c.a0), history.v);
        x_tilde.add(-dt * c.a2 / (c.a0 * c.a0), history.v_previous);
        return dt / c.a0;
      }

      void
      advance(const TimeHistory &history,
              const VectorType  &y,
              const double       dt,
              TimeHistory       &next) const override
      {
        // Then the acceleration M^{-1} f(x_{n+1}) that the step's equation
        // holds: its velocity formula applied to the velocities.
        if (first_step(history))
          {
            start->advance(history, y, dt, next);
            next.acceleration = next.v;
            next.acceleration -= history.v;
          }
        else
          {
            const Coefficients c = coefficients(history, dt);
            next.v               = y;
            next.v *= c.a0;
            next.v.add(c.a1, history.u, c.a2, history.u_previous);
            next.v /= dt;
            next.u            = y;
            next.acceleration = next.v;
            next.acceleration *= c.a0;
            next.acceleration.add(c.a1, history.v, c.a2, history.v_previous);
          }
        next.acceleration /= dt;
        next.acceleration_time  = history.time + dt;
        next.has_acceleration   = true;
        next.u_previous         = history.u;
        next.v_previous         = history.v;
        next.previous_time_step = dt;
      }

      unsigned int
      local_error(const TimeHistory &before,
                  const TimeHistory &after,
                  const double       dt,
                  VectorType        &error) const override
      {
        if (first_step(before))
          return start->local_error(before, after, dt, error);
        const double w = coefficients(before, dt).ratio;
        const double constant =
          (1.0 + w) * (1.0 + w) / (6.0 * w * (1.0 + 2.0 * w));
        // x''' from the accelerations of this step and the last.
        error = after.acceleration;
        error -= before.acceleration;
        error *= constant * dt * dt * dt /
                 (after.acceleration_time - before.acceleration_time);
        return 3;
      }

    private:
      static bool
      first_step(const TimeHistory &history)
      {
        return history.previous_time_step == 0.0;
      }

      std::unique_ptr<IntegrationScheme> start;
    };
  } // namespace

  std::unique_ptr<IntegrationScheme>
  make_bdf2()
  {
    return std::make_unique<Bdf2>();
  }
} // namespace vbe
