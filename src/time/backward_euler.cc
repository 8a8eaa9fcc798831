#include <vbe/time/integration_scheme.h>

// Backward Euler: M (x_{n+1} - x_n - dt v_n) / dt^2 = f(x_{n+1}), so
// x_tilde = x_n + dt v_n, h = dt, v_{n+1} = (x_{n+1} - x_n) / dt.

namespace vbe
{
  namespace
  {
    class BackwardEuler : public IntegrationScheme
    {
    public:
      std::string
      name() const override
      {
        return "backward_euler";
      }

      unsigned int
      order() const override
      {
        return 1;
      }

      double
      inertial_predictor(const TimeHistory &history,
                         const double       dt,
                         VectorType        &x_tilde) const override
      {
        x_tilde = history.u;
        x_tilde.add(dt, history.v);
        return dt;
      }

      void
      advance(const TimeHistory &history,
              const VectorType  &y,
              const double       dt,
              TimeHistory       &next) const override
      {
        next.v = y;
        next.v -= history.u;
        next.v /= dt;
        next.u                  = y;
        next.previous_time_step = dt;
      }

      // Against the trapezoidal rule x_n + dt (v_n + v_{n+1}) / 2, whose
      // local error is O(dt^3): BE's is dt^2 / 2 x'' + O(dt^3).
      unsigned int
      local_error(const TimeHistory &before,
                  const TimeHistory &after,
                  const double       dt,
                  VectorType        &error) const override
      {
        error = after.v;
        error -= before.v;
        error *= 0.5 * dt;
        return 2;
      }
    };
  } // namespace

  std::unique_ptr<IntegrationScheme>
  make_backward_euler()
  {
    return std::make_unique<BackwardEuler>();
  }
} // namespace vbe
