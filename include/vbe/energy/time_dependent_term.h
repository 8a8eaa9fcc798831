#pragma once

#include <vbe/fem/discretization.h>

namespace vbe
{
  /**
   * @brief A term whose data move with time (loads f(t), moving
   * obstacles): the integrator moves them to each attempt's t_{n+1}
   * before E_n is evaluated.
   */
  template <int dim>
  class TimeDependentTerm
  {
  public:
    virtual ~TimeDependentTerm() = default;

    /** Moves the data to @p time; not to be called during an evaluation. */
    virtual void
    set_time(double time) = 0;

    /**
     * Changes the free entries of a start @p x that the move made
     * infeasible for this term (an obstacle that moved onto the body), so
     * that a minimizer can start from it; nothing by default.
     */
    virtual void
    make_admissible(VectorType &x) const
    {
      (void)x;
    }

    /** Whether a minimizer may start at @p guess when it could start at
     * @p start: false when the straight path between them leaves the
     * term's domain (a predictor that jumps past an obstacle). */
    virtual bool
    admits_guess(const VectorType &start, const VectorType &guess) const
    {
      (void)start;
      (void)guess;
      return true;
    }

    /** Whether the prescribed boundary motion of an attempt, the straight
     * path from x_n = X + @p u_n to the start @p start that differs from it
     * in the constrained entries, stays in the term's domain (a clamped
     * edge moved through another part of the surface would start the
     * minimization from a crossed state that no barrier sees); true by
     * default. */
    virtual bool
    admits_boundary_motion(const VectorType &u_n, const VectorType &start) const
    {
      (void)u_n;
      (void)start;
      return true;
    }

    /** An attempt of a step of length @p dt starts from x_n = X + @p u_n
     * (for data lagged from x_n, such as friction); nothing by default. */
    virtual void
    begin_step(const VectorType &u_n, double dt)
    {
      (void)u_n;
      (void)dt;
    }
  };
} // namespace vbe
