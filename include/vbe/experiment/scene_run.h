#pragma once

#include <vbe/experiment/run.h>
#include <vbe/experiment/progress_line.h>
#include <vbe/experiment/scene.h>
#include <vbe/experiment/simulation.h>
#include <vbe/io/checkpoint.h>
#include <vbe/io/csv_writer.h>
#include <vbe/io/solution_writer.h>
#include <vbe/solvers/linear/linear_solver_parameters.h>
#include <vbe/solvers/nonlinear/minimizer.h>
#include <vbe/time/time_integrator.h>

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/timer.h>

#include <mpi.h>

#include <chrono>
#include <memory>
#include <map>
#include <optional>
#include <sstream>
#include <string>

namespace vbe
{
  /** The scene's thread count for the run, the previous one after. */
  class ThreadLimit
  {
  public:
    /** @p n threads (0: leave the count as it is). */
    explicit ThreadLimit(unsigned int n);
    ~ThreadLimit();

  private:
    const unsigned int previous;
  };

  /**
   * @brief One run of a scene (run_scene), in named phases:
   * everything is checked before anything is written, then steps are
   * taken and recorded. Internal to the experiment module; its members
   * live in src/experiment/run.cc (setup and the step loop),
   * run_output.cc (the output folder and its CSV files), run_report.cc
   * (the report on screen) and run_checkpoint.cc (checkpoints, resume and
   * stop by signal).
   */
  template <int dim>
  class SceneRun
  {
  public:
    /** Builds and checks everything, reads the checkpoint to resume from,
     * prepares the output folder and opens its files (InputError,
     * OutputError). */
    SceneRun(const Scene &scene, MPI_Comm comm, const RunOptions &options);

    /** Takes the steps to the end time (or a failure, or a stop). */
    RunResult
    execute();

  private:
    using Clock = std::chrono::steady_clock;

    const Scene                          &scene;
    MPI_Comm                              comm;
    const RunOptions                     &options;
    const Clock::time_point               start;
    const bool                            root;
    dealii::ConditionalOStream            out;
    ThreadLimit                           threads;
    Simulation<dim>                       sim;
    const std::string                     dir;
    std::ostringstream                    timing_text;
    dealii::TimerOutput                   timer;
    LinearSolverParameters                linear; // 'auto' resolved
    bool matrix_free_newton = false; // Newton's systems matrix-free
    unsigned int matrix_free_mesh_levels = 0; // its coarser meshes
    std::unique_ptr<Minimizer<dim>>       minimizer;
    std::unique_ptr<TimeIntegrator<dim>>  integrator;
    std::unique_ptr<SolutionWriter<dim>>  writer;
    CsvWriter                             statistics, probes, iterations;
    CsvWriter                             body_forces; // between bodies
    CsvWriter                             contact_forces; // with contact
    RunResult                             result;
    unsigned int                          step         = 0;
    unsigned int                          last_written = 0;
    std::vector<double> last_probe_values; // dim per probe, last state
    double              last_probe_time = 0.0;
    /** A checkpoint being resumed from, until its state is handed on. */
    struct Resumed
    {
      std::string     folder;
      CheckpointState state;
      TimeHistory     history;
      double          previous_error_ratio = 1.0; // the dt controller's
    };
    std::optional<Resumed> resumed;
    CheckpointIdentity     identity;
    double                 wall_offset = 0.0; // wall time before a resume
    Clock::time_point      last_checkpoint = Clock::now();
    unsigned int           last_checkpoint_step = 0;
    /** The progress report on screen, made when the steps begin. */
    std::unique_ptr<ProgressLine> progress;
    unsigned int                  first_step = 0; // of this process

    // The setup and the step loop (run.cc).

    /** Seconds from @p start to now. */
    static double
    seconds_since(Clock::time_point start);

    /** Wall time of the whole run, the part before a resume included. */
    double
    elapsed() const;

    /** The backend the scene names, with 'auto' of the linear solver
     * resolved into @p linear. */
    std::unique_ptr<Minimizer<dim>>
    make_minimizer();

    /** x_0 and v_0 of the scene at t = 0. */
    void
    set_initial_state();

    /** Advances, records and writes one step; false when the run failed. */
    bool
    take_step();

    /** The run stops: count the failed step's work and say why. */
    void
    record_failure(const StepReport &report);

    /** The statistics row of an accepted step, work of retries included. */
    StepStatistics
    statistics_of(const StepReport &report) const;

    /** The final displacement at the points a comparison asked for. */
    void
    sample_final_state();

    // The output folder and its CSV files (run_output.cc).

    /** Creates the output folder and writes parameters.prm there, or
     * throws InputError on every rank if it cannot. */
    void
    prepare_output_directory();

    /** Removes a previous run's frames and checkpoints: all of them
     * (@p fresh) or those after @p after_step. */
    void
    remove_later_outputs(unsigned int after_step, bool fresh);

    /** The writer of the frames and the CSV files, new or continued. */
    void
    open_outputs();

    /** One row of statistics.csv and of probes.csv per accepted state
     * (and of body_forces.csv per body). */
    void
    record(const StepStatistics &row);

    /** The rows of body_forces.csv of the accepted state @p row. */
    void
    record_body_forces(const StepStatistics &row);

    /** The rows of contact_forces.csv of the accepted state @p row. */
    void
    record_contact_forces(const StepStatistics &row);

    /** The contact forces at u as fields of the frames. */
    std::vector<typename SolutionWriter<dim>::ExtraField>
    contact_fields(const VectorType &u) const;

    /** contact_surface-<step>.vtp: the contact surface at this state. */
    void
    write_surface(unsigned int step_number);

    /** Row and frame of the state at t = 0, then the header. */
    void
    record_initial_state();

    /** The iterations of every attempt of a step into the iteration log. */
    void
    log_iterations(const StepReport &report);

    /** Stops every rank together when a CSV row could not be written. */
    void
    check_outputs();

    // The report on screen (run_report.cc).

    /** The scene, its size and solver, and the column heads of the steps. */
    void
    print_header();

    /** The line of one step. */
    void
    print_step(const StepStatistics &row);

    /** The timings (also into timings.txt) and the outcome of the run. */
    void
    report_end();

    /** The displacement at each probe point at the last accepted state. */
    void
    print_final_probes();

    // Checkpoints (run_checkpoint.cc).

    /** What a checkpoint of this run must match, fixed at its start. */
    CheckpointIdentity
    make_identity() const;

    /** Reads and checks the checkpoint to resume from (InputError). */
    void
    load_checkpoint();

    /** The integrator's scalars of the checkpoint being resumed. */
    void
    restore_time_scalars(Resumed                             &r,
                         const std::map<std::string, double> &saved);

    /** The state after this step, for a run to continue from. */
    void
    checkpoint();

    /** Ends the run after this step: its last frame, a checkpoint and
     * how to continue. */
    void
    stop_by_signal(int signal);
  };
} // namespace vbe
