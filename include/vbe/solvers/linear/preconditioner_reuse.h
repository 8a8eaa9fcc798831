#pragma once

#include <vbe/solvers/linear/linear_solver_parameters.h>

#include <algorithm>
#include <cmath>

namespace vbe
{
  /**
   * @brief When a multigrid preconditioner (ML AMG, the assembled or the
   * matrix-free p-multigrid) is rebuilt and when an older one is kept:
   * 'AMG reuse = adaptive' keeps it until a solve needs more than 'AMG
   * rebuild factor' times the Krylov iterations per decade of residual
   * reduction of the first solve after the last rebuild; 'interval'
   * rebuilds every 'AMG rebuild interval' setups.
   */
  class PreconditionerReuse
  {
  public:
    explicit PreconditionerReuse(const LinearSolverParameters &parameters)
      : adaptive(parameters.amg_reuse == "adaptive")
      , interval(parameters.amg_rebuild_interval)
      , factor(parameters.amg_rebuild_factor)
    {}

    /** Counts a setup; true if it must rebuild (@p forced: it must, e.g.
     * there is no preconditioner or the operator changed shape). */
    bool
    rebuild_due(const bool forced)
    {
      bool rebuild = forced;
      if (!rebuild)
        rebuild = adaptive ? rebuild_requested :
                             interval <= 1 || n_setups % interval == 0;
      ++n_setups;
      lagged = !rebuild;
      return rebuild;
    }

    /** A fresh preconditioner was built: judge the next solves by it. */
    void
    rebuilt()
    {
      lagged                          = false;
      rebuild_requested               = false;
      reference_iterations_per_decade = 0;
    }

    /** Forgets everything, as a new solver would. */
    void
    reset()
    {
      rebuilt();
      n_setups = 0;
    }

    /** Whether the preconditioner comes from an older operator. */
    bool
    is_lagged() const
    {
      return lagged;
    }

    /** Asks for a rebuild before the next setup when @p iterations to the
     * relative residual @p tolerance are too many per decade ('adaptive'). */
    void
    judge(const unsigned int iterations, const double tolerance)
    {
      if (!adaptive)
        return;
      // Krylov iterations per decade of residual reduction: comparable
      // between solves of different tolerance (Eisenstat-Walker).
      const double per_decade =
        std::max(iterations, 1u) /
        std::max(1.0, -std::log10(std::max(tolerance, 1e-16)));
      if (reference_iterations_per_decade == 0)
        reference_iterations_per_decade = per_decade;
      else if (per_decade > factor * reference_iterations_per_decade)
        rebuild_requested = true;
    }

    /**
     * @p solve() with the kept preconditioner, judged for the next reuse.
     * Where it fails with a lagged one (from an older operator, which may
     * be what failed), @p rebuild() and @p solve() again, the iterations of
     * both counted. Both return a report with success and iterations.
     */
    template <typename Solve, typename Rebuild>
    auto
    solve_or_rebuild(const Solve &solve, const Rebuild &rebuild,
                     const double tolerance) -> decltype(solve())
    {
      auto report = solve();
      if (!report.success && lagged)
        {
          const unsigned int lagged_iterations = report.iterations;
          report = rebuild();
          if (report.success)
            report = solve();
          report.iterations += lagged_iterations;
          return report;
        }
      if (report.success)
        judge(report.iterations, tolerance);
      return report;
    }

  private:
    bool         adaptive;
    unsigned int interval;
    double       factor;
    unsigned int n_setups                        = 0;
    double       reference_iterations_per_decade = 0;
    bool         lagged                          = false;
    bool         rebuild_requested               = false;
  };
} // namespace vbe
