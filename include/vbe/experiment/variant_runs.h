#pragma once

#include <vbe/experiment/run.h>
#include <vbe/experiment/scene.h>

#include <mpi.h>

#include <string>
#include <vector>

namespace vbe
{
  /** One run's work and its errors against the reference run. */
  struct ComparisonRow
  {
    std::string  label;
    bool         success = false;
    std::string  failure;
    unsigned int converged_steps = 0, planned_steps = 0, retries = 0;
    double       wall_seconds = 0, assembly_seconds = 0, linear_seconds = 0;
    unsigned int repeats          = 1; // runs; wall_seconds is the fastest
    double       wall_seconds_max = 0; // the slowest of them
    unsigned int iterations = 0, linear_iterations = 0;
    unsigned int energy_evaluations = 0, jacobian_setups = 0;
    double       l2_error     = -1; // mass-weighted RMS at the end time, m
    double       probe_error  = -1; // max over shared times and probes, m
    double       energy_error = -1; // relative, at the end time
  };

  /** A run that may fail without stopping the experiment. */
  struct VariantRun
  {
    RunResult    result;
    bool         completed = false; // reached the end time
    unsigned int repeats   = 1;     // runs this is the fastest of
    double       slowest_wall_seconds = 0;
  };

  /** Runs @p scene; an exception becomes a failed run with its reason. */
  VariantRun
  run_quietly(const Scene &scene, MPI_Comm comm, const RunOptions &options);

  /**
   * The fastest of @p repeats runs of @p scene (fewer if one fails), with
   * the slowest wall time: the answers are the same bits, the wall times
   * are the machine's noise.
   */
  VariantRun
  fastest_run(const Scene       &scene,
              MPI_Comm           comm,
              const RunOptions  &options,
              unsigned int       repeats);

  /**
   * @brief The error measures that `vbe compare` and `vbe sweep` share: at
   * the end time, the mass-weighted RMS difference of the displacement at
   * the quadrature points of the base scene's mesh (so a reference on a
   * finer mesh or with a smaller dt is sampled at the same points), the
   * largest probe difference over the times both runs have, and the
   * relative difference of the total energy.
   */
  class ErrorMeasure
  {
  public:
    ErrorMeasure(const Scene &base, MPI_Comm comm);

    /** Options that make a run sample its final state at the points. */
    const RunOptions &
    options() const
    {
      return run_options;
    }
    RunOptions &
    options()
    {
      return run_options;
    }

    /** The run every later one is judged against (must have completed). */
    void
    set_reference(const VariantRun &reference);

    /** Work counters of @p run and, if it completed, its errors. */
    ComparisonRow
    measure(const std::string &label, const VariantRun &run) const;

  private:
    MPI_Comm            comm;
    unsigned int        dim;
    double              end_time;
    RunOptions          run_options;
    std::vector<double> weights; // rho JxW of each owned sample point
    double              weight_sum   = 0;
    double              energy_scale = 1;
    VariantRun          reference;
  };

  /**
   * One run of an experiment: @p file with @p overrides, then @p extra,
   * quiet, VTU only at the end, writing into @p output_directory (apart
   * from the experiment's tables, which may go into doc/). Throws
   * InputError, so every run is checked before any runs.
   */
  Scene
  experiment_scene(const std::string              &file,
                   const std::vector<std::string> &overrides,
                   const std::vector<std::string> &extra,
                   const std::string              &output_directory);

  /**
   * What makes a run the reference of `vbe compare` and `vbe sweep`:
   * Newton without an iteration budget at @p tolerance, with @p time_step,
   * @p minimum_time_step and @p refinements. Both experiments take their
   * reference from here, so that it is judged the same way in both.
   */
  std::vector<std::string>
  reference_overrides(double       tolerance,
                      double       time_step,
                      double       minimum_time_step,
                      unsigned int refinements);

  /**
   * Runs the @p reference scene of an experiment with @p options and makes
   * it the reference of @p errors. Throws std::runtime_error "@p what
   * failed: <reason>" if it does not reach the end time: without it no
   * run can be judged.
   */
  VariantRun
  run_reference(const Scene       &reference,
                MPI_Comm           comm,
                const RunOptions  &options,
                ErrorMeasure      &errors,
                const std::string &what);

  /** The folder of an experiment's tables: @p directory if set, else
   * <Output/Directory of @p base>/@p name. */
  std::string
  experiment_directory(const std::string &directory,
                       const Scene       &base,
                       const std::string &name);

  /** @p text as a CSV cell: its commas become semicolons. */
  std::string
  csv_cell(std::string text);

  /**
   * Runs the Python script @p script on the experiment folder
   * @p directory, its output into plot.log there; false if it failed. The
   * plots and reports it makes are a convenience: their absence is
   * reported by the caller, not fatal.
   */
  bool
  run_plot_script(const std::string &script, const std::string &directory);

  /** "%.17g": a number that --set reads back to the same double. */
  std::string
  exact_text(double v);
} // namespace vbe
