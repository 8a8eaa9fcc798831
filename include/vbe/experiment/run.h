#pragma once

#include <limits>

#include <vbe/experiment/scene.h>

#include <mpi.h>

#include <array>
#include <map>
#include <string>
#include <vector>

namespace vbe
{
  /** One row of statistics.csv. */
  struct StepStatistics
  {
    unsigned int step              = 0;
    double       time              = 0.0;
    double       time_step         = 0.0;
    unsigned int newton_iterations = 0;
    unsigned int linear_iterations = 0;
    unsigned int retries           = 0;
    unsigned int energy_evaluations  = 0; // incl. failed attempts
    unsigned int hessian_evaluations = 0; // Jacobian setups
    unsigned int failed_iterations   = 0; // spent in attempts that failed
    unsigned int projected_fallbacks   = 0; // Newton fallback chain use,
    unsigned int regularized_fallbacks = 0; // summed over the attempts
    unsigned int gradient_fallbacks    = 0; // of the step
    unsigned int feasibility_cuts      = 0;
    double       gradient_norm     = 0.0;
    double       max_step_over_dt  = 0.0;
    double       elastic_energy    = 0.0;
    double       kinetic_energy    = 0.0;
    double       gravitational_energy = 0.0;
    double       load_energy       = 0.0; // -f . u of the dead loads
    double       barrier_energy    = 0.0; // contact barrier B(x)
    double       min_distance      = -1.0; // the smaller of the two below
    double       min_obstacle_distance = -1.0; // -1: none
    double       min_surface_distance  = -1.0; // between primitives
    double       contact_force     = 0.0; // sum of |resultant| per obstacle
    double       total_energy      = 0.0;
    /** Total linear momentum M v (0 without inertia): conserved where no
     * external force acts, e.g. by contact between free bodies. */
    std::array<double, 3> momentum = {{0.0, 0.0, 0.0}};
    double       potential_start   = 0.0; // E_n(x_n)
    double       potential_predictor = 0.0; // E_n(chi_n)
    double       potential_final   = 0.0; // E_n(x_{n+1})
    double       min_J             = 1.0;
    double       exact_l2_error    = -1.0; // -1: the scene gives no exact u
    bool         converged         = true;
    double       wall_seconds      = 0.0;
    /** The step's minimum certificate (MinimizerReport): -1 / NaN where
     * not checked. */
    int          negative_eigenvalues = -1;
    double       smallest_eigenvalue  = std::numeric_limits<double>::quiet_NaN();
    unsigned int saddle_escapes       = 0;
    /** The integrator's local error estimate of the step (m; NaN without
     * inertia) and the attempts it rejected (Time / Adaptive). */
    double       error_estimate       = std::numeric_limits<double>::quiet_NaN();
    unsigned int rejections           = 0;
    /** Whether the scheme's fallback took the step (doc/integrators.md). */
    bool         integrator_fallback  = false;
  };

  /** Extra measurements a comparison asks of a run. */
  struct RunOptions
  {
    /** Points (dim coordinates each, flattened) owned by this rank at
     * which the final displacement is sampled. */
    std::vector<double> sample_points;
    /** Step whose gradient-norm history is kept (0: none). */
    unsigned int history_step = 0;
    /** Keep every step's statistics and probe values in RunResult (for
     * comparisons); a plain run does not, so its memory stays flat. */
    bool keep_steps = true;
    /** A checkpoint folder, or an output folder whose newest checkpoint
     * the run continues from (empty: start at t = 0). */
    std::string resume_from;
    /** Print where the output went, even when the scene is quiet (an
     * experiment's runs do not: the experiment names its own folder). */
    bool announce_output = true;
  };

  /** What a run did; the same on every rank. */
  struct RunResult
  {
    unsigned int                planned_steps = 0; // end time / dt
    std::map<std::string, double> section_seconds; // TimerOutput sections
    std::vector<double>         samples;          // dim per sample point
    std::vector<double>         history;          // |g| per iteration of history_step
    bool                        success = false;
    std::string                 failure;          // empty on success
    std::vector<StepStatistics> steps;            // step 0 is the initial state
    std::vector<std::vector<double>> probe_displacements; // per step: dim * n_probes
    double                      wall_seconds = 0.0;
    /** Work spent on the step that failed (iterations, E evaluations,
     * Hessian setups over all its attempts); zero for a successful run. */
    unsigned int failed_step_iterations = 0, failed_step_energy_evaluations = 0,
                 failed_step_hessian_evaluations = 0;
  };

  /**
   * @brief Builds everything the scene needs and checks it against the
   * mesh (boundary ids, material ids, probe points) without writing a
   * file. Returns the mesh line the run's header prints (mesh_line).
   * Throws InputError.
   */
  std::string
  validate_scene(const Scene &scene, MPI_Comm communicator);

  /**
   * Makes SIGINT and SIGTERM ask a running scene to stop: it finishes the
   * step in progress, writes the last state and its rows (all outputs stay
   * whole) and returns a failed RunResult that names the signal. Every
   * rank stops after the same step (the request is shared each step).
   */
  void
  stop_on_signals();

  /**
   * @brief Runs a scene: output into scene.output.directory (created only
   * after every check passed). Throws InputError on bad input; a run whose
   * minimization fails at the minimum dt returns success = false with the
   * reason, keeping the output of every accepted step.
   */
  RunResult
  run_scene(const Scene      &scene,
            MPI_Comm          communicator,
            const RunOptions &options = RunOptions());
} // namespace vbe
