#pragma once

namespace vbe
{
  /**
   * @brief The PI step-size controller (Gustafsson; Hairer and Wanner II,
   * IV.2): with r = error / tolerance and the local error ~ dt^k,
   *   accepted (r <= 1): dt_new = dt s r^(-0.7/k) r_prev^(0.4/k),
   *   rejected (r > 1):  dt_new = dt max(min_factor, s r^(-1/k)),
   * s = 0.9, the factor kept in [min_factor, max_factor], and no growth
   * right after a rejection. The integral part alone would follow the
   * error; the proportional part damps the oscillation of dt that it
   * causes where stability, not accuracy, limits the step.
   */
  class StepSizeController
  {
  public:
    StepSizeController(double tolerance, double max_factor);

    /** Whether a step with @p error is accepted. */
    bool
    accepts(double error) const
    {
      return !(error > tolerance);
    }

    /** The next dt after an accepted step of length @p dt. */
    double
    after_accepted(double dt, double error, unsigned int k);

    /** The dt of the retry after a rejected step of length @p dt. */
    double
    after_rejected(double dt, double error, unsigned int k);

    /** r of the last accepted step (checkpointed). */
    double
    previous_ratio() const
    {
      return last_ratio;
    }
    void
    restore(double previous_ratio)
    {
      last_ratio = previous_ratio;
    }

  private:
    double tolerance;
    double max_factor;
    double last_ratio    = 1.0;
    bool   just_rejected = false;
  };
} // namespace vbe
