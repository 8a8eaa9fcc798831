#include <vbe/time/integration_scheme.h>

// The implicit midpoint rule for (x, v):
//   x_{n+1} = x_n + dt (v_n + v_{n+1}) / 2,  M (v_{n+1} - v_n) = dt f(z),
//   z = (x_n + x_{n+1}) / 2.
// Eliminating v_{n+1} = 4 (z - x_n) / dt - v_n gives
//   M (z - x_tilde) / (dt/2)^2 = f(z),  x_tilde = x_n + dt/2 v_n,
// a backward Euler step of length dt/2 for z at t_n + dt/2; then
// x_{n+1} = 2 z - x_n. Local error dt^3 / 12 x''' (as the trapezoidal
// rule's), x''' from the accelerations at successive midpoints.

namespace vbe
{
  namespace
  {
    class ImplicitMidpoint : public IntegrationScheme
    {
    public:
      ImplicitMidpoint()
        : backward_euler(make_backward_euler())
      {}

      // A stiff contact (omega dt >> 1 in the barrier) mirrors x_n about
      // z, past the obstacle, at any dt the halving could reach: such a
      // step is a backward Euler step, which lands on its unknown.
      const IntegrationScheme *
      fallback() const override
      {
        return backward_euler.get();
      }

      std::string
      name() const override
      {
        return "implicit_midpoint";
      }

      unsigned int
      order() const override
      {
        return 2;
      }

      // Only for the first step's error estimate (a_0 at t = 0).
      bool
      needs_initial_acceleration() const override
      {
        return true;
      }

      double
      unknown_fraction() const override
      {
        return 0.5;
      }

      double
      inertial_predictor(const TimeHistory &history,
                         const double       dt,
                         VectorType        &x_tilde) const override
      {
        x_tilde = history.u;
        x_tilde.add(0.5 * dt, history.v);
        return 0.5 * dt;
      }

      void
      advance(const TimeHistory &history,
              const VectorType  &z,
              const double       dt,
              TimeHistory       &next) const override
      {
        next.u = z;
        next.u.sadd(2.0, -1.0, history.u); // 2 z - x_n
        next.v = z;
        next.v -= history.u;
        next.v.sadd(4.0 / dt, -1.0, history.v); // 4 (z - x_n) / dt - v_n
        next.acceleration = next.v;
        next.acceleration -= history.v;
        next.acceleration /= dt; // M^{-1} f(z)
        next.acceleration_time  = history.time + 0.5 * dt;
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
        error *= dt * dt * dt /
                 (12.0 * (after.acceleration_time - before.acceleration_time));
        return 3;
      }

    private:
      std::unique_ptr<IntegrationScheme> backward_euler;
    };
  } // namespace

  std::unique_ptr<IntegrationScheme>
  make_implicit_midpoint()
  {
    return std::make_unique<ImplicitMidpoint>();
  }
} // namespace vbe
