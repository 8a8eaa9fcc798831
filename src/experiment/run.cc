#include <vbe/base/input_error.h>
#include <vbe/experiment/run.h>
#include <vbe/experiment/scene_run.h>
#include <vbe/experiment/scene_summary.h>
#include <vbe/experiment/simulation.h>
#include <vbe/fem/linear_coarse_level.h>
#include <vbe/io/output_error.h>
#include <vbe/solvers/linear/linear_solver.h>
#include <vbe/solvers/linear/matrix_free_multigrid.h>
#include <vbe/solvers/nonlinear/certified_minimizer.h>
#include <vbe/solvers/nonlinear/kinsol_minimizer.h>
#include <vbe/solvers/nonlinear/newton.h>
#include <vbe/solvers/nonlinear/rol_minimizer.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/mpi_remote_point_evaluation.h>
#include <deal.II/base/multithread_info.h>
#include <deal.II/numerics/vector_tools_evaluate.h>

#include <cmath>
#include <csignal>
#include <iostream>

// The setup of a run and its step loop; what it writes is in
// run_output.cc and run_report.cc, its checkpoints in run_checkpoint.cc.

namespace vbe
{
  namespace
  {
    // The signal that asked for a stop (0: none); set by the handler only.
    volatile std::sig_atomic_t stop_signal = 0;

    extern "C" void
    request_stop(const int signal)
    {
      stop_signal = signal;
    }
  } // namespace

  ThreadLimit::ThreadLimit(const unsigned int n)
    : previous(dealii::MultithreadInfo::n_threads())
  {
    if (n > 0)
      dealii::MultithreadInfo::set_thread_limit(n);
  }

  ThreadLimit::~ThreadLimit()
  {
    dealii::MultithreadInfo::set_thread_limit(previous);
  }

  template <int dim>
  double
  SceneRun<dim>::seconds_since(const Clock::time_point start)
  {
    return std::chrono::duration<double>(Clock::now() - start).count();
  }

  template <int dim>
  SceneRun<dim>::SceneRun(const Scene      &scene,
                          MPI_Comm          comm,
                          const RunOptions &options)
    : scene(scene)
    , comm(comm)
    , options(options)
    , start(Clock::now())
    , root(dealii::Utilities::MPI::this_mpi_process(comm) == 0)
    , out(std::cout, root && !scene.output.quiet)
    , threads(scene.discretization.assembly_threads)
    , sim(scene, comm) // every check happens here
    , dir(scene.output.directory)
    , timer(timing_text, dealii::TimerOutput::never,
            dealii::TimerOutput::wall_times)
  {
    identity = make_identity();
    sim.potential.time_global_terms(&timer); // "surface contact" in timings
    if (!options.resume_from.empty())
      load_checkpoint(); // checked whole before anything is touched
    prepare_output_directory(); // only now, with the scene known good
    minimizer  = make_minimizer();
    integrator = std::make_unique<TimeIntegrator<dim>>(
      scene.time, scene.nonlinear.initial_guess, sim.disc, sim.potential,
      sim.inertia, sim.mass.get(), *minimizer,
      !scene.boundary.prescribed_ids.empty() || scene.loads.time_dependent() ||
        scene.contact.moving());
    std::vector<std::shared_ptr<TimeDependentTerm<dim>>> timed(
      sim.dead_loads.begin(), sim.dead_loads.end());
    if (sim.contact)
      timed.push_back(sim.contact);
    if (sim.friction)
      timed.push_back(sim.friction); // after the contact: same time
    if (sim.surface_contact)
      timed.push_back(sim.surface_contact); // the predictor's path
    if (sim.surface_friction)
      timed.push_back(sim.surface_friction); // lags from x_n, kappa
    integrator->follow_time(timed);
    integrator->stop_at_multiples_of(scene.output.time_interval);
    if (resumed)
      integrator->restore_state(resumed->history, resumed->state.time_step,
                                resumed->previous_error_ratio);
    else
      set_initial_state();
    // The CSVs are opened by rank 0 only: its verdict is shared.
    std::string failure;
    try
      {
        open_outputs();
      }
    catch (const OutputError &e)
      {
        failure = e.what();
      }
    failure = failure_on_any_rank(failure, comm,
                                  "rank 0 could not open its CSV files");
    if (!failure.empty())
      throw OutputError(failure);
    if (resumed)
      writer->restore_series(resumed->state.frames);
  }

  template <int dim>
  RunResult
  SceneRun<dim>::execute()
  {
    result.planned_steps = static_cast<unsigned int>(
      std::ceil(scene.time.end_time / scene.time.time_step - 1e-9));
    if (resumed)
      print_header();
    else
      record_initial_state();
    resumed.reset(); // its vectors are the integrator's now
    result.success = true;
    first_step     = step;
    progress       = std::make_unique<ProgressLine>(
      std::cout, root && !scene.output.quiet,
      scene.output.progress_interval, integrator->time(),
      scene.time.end_time);
    while (!integrator->finished())
      {
        if (!take_step())
          break;
        // Shared, so that every rank stops (or checkpoints) after the
        // same step: the signal and whether any rank's clock is due.
        const std::vector<int> local = {
          static_cast<int>(stop_signal),
          scene.output.checkpoint_wall_interval > 0 &&
            seconds_since(last_checkpoint) >=
              scene.output.checkpoint_wall_interval};
        std::vector<int> shared(2);
        dealii::Utilities::MPI::max(local, comm, shared);
        const int  signal = shared[0];
        const bool due =
          shared[1] != 0 || (scene.output.checkpoint_interval > 0 &&
                             step % scene.output.checkpoint_interval == 0);
        if (signal != 0 && !integrator->finished())
          {
            stop_by_signal(signal);
            break;
          }
        if (due && !integrator->finished())
          checkpoint();
      }
    // The end is a checkpoint too: a run can be continued beyond it.
    const bool checkpointing = scene.output.checkpoint_interval > 0 ||
                               scene.output.checkpoint_wall_interval > 0;
    if (result.success && checkpointing && last_checkpoint_step != step)
      checkpoint();
    if (!result.success && last_written != step)
      writer->write(step, integrator->time(), integrator->displacement(),
                    integrator->velocity()); // keep the last good state
    progress->finish(integrator->time(), step - first_step);
    result.wall_seconds = elapsed();
    result.section_seconds =
      timer.get_summary_data(dealii::TimerOutput::total_wall_time);
    sample_final_state();
    report_end();
    return result;
  }

  // Wall time of the whole run, the part before a resume included.
  template <int dim>
  double
  SceneRun<dim>::elapsed() const
  {
    return wall_offset + seconds_since(start);
  }

  template <int dim>
  std::unique_ptr<Minimizer<dim>>
  SceneRun<dim>::make_minimizer()
  {
    LinearProblemSize size;
    size.dimension = dim;
    size.degree    = scene.discretization.fe_degree;
    size.n_dofs    = sim.disc.dof_handler.n_dofs();
    size.n_ranks   = dealii::Utilities::MPI::n_mpi_processes(comm);
    linear = resolve_linear_solver(scene.linear, size);
    const bool every_iteration =
      scene.nonlinear.certificate.check == "every_iteration";
    const MatrixFreeChoice matrix_free = choose_matrix_free(
      scene.linear, linear, size, sim.potential,
      hessian_projection_from_name(scene.nonlinear.hessian_projection),
      scene.nonlinear.backend, every_iteration);
    if (scene.linear.matrix_free == "on" && !matrix_free.use)
      throw InputError(scene.file, "Linear solver/Matrix free",
                       "'on', but " + matrix_free.refusal);
    const CertificateParameters certificate =
      resolve_certificate(scene.nonlinear.certificate,
                          scene.nonlinear.backend,
                          linear.solver,
                          scene.nonlinear.hessian_projection);
    // Matrix-free, only a certificate assembles (the modes are its AMG's).
    const bool assembled_solves =
      !matrix_free.use || certificate.check != "never";
    MultigridData multigrid;
    if ((linear.preconditioner == "amg" || linear.preconditioner == "pmg") &&
        assembled_solves)
      multigrid.rigid_body_modes = sim.disc.rigid_body_modes();
    if (linear.preconditioner == "pmg" && size.degree >= 2 && !matrix_free.use)
      multigrid.coarse_level = make_linear_coarse_level(sim.disc);
    std::unique_ptr<Minimizer<dim>> backend;
    if (scene.nonlinear.backend == "kinsol")
      backend = std::make_unique<KinsolMinimizer<dim>>(
        scene.nonlinear, linear, sim.convergence, multigrid, &timer);
    else if (scene.nonlinear.backend == "rol")
      backend = std::make_unique<RolMinimizer<dim>>(
        scene.nonlinear, linear, sim.convergence, multigrid, &timer);
    else
      {
        auto newton = std::make_unique<NewtonMinimizer<dim>>(
          scene.nonlinear, linear, sim.convergence, multigrid,
          sim.mass.get(), &timer);
        newton->count_inertia_each_iteration(every_iteration);
        matrix_free_newton = matrix_free.use;
        if (matrix_free.use)
          {
            auto multigrid_levels =
              std::make_unique<MatrixFreeMultigrid<dim>>(sim.potential, linear);
            matrix_free_mesh_levels = multigrid_levels->n_mesh_levels();
            newton->use_matrix_free(std::move(multigrid_levels));
            sim.mass->use_matrix_free(); // and no mass matrix either
            sim.potential.use_matrix_free(); // E and g by sum factorization
          }
        backend = std::move(newton);
      }
    if (certificate.check == "never")
      return backend;
    return std::make_unique<CertifiedMinimizer<dim>>(
      std::move(backend),
      std::make_unique<MinimumCertifier<dim>>(certificate, linear, multigrid,
                                              sim.mass->matrix(), &timer),
      certificate, sim.convergence.length_scale,
      scene.nonlinear.max_backtracking_steps);
  }

  template <int dim>
  void
  SceneRun<dim>::set_initial_state()
  {
    const VectorType u0 = sim.initial_displacement();
    VectorType       v0;
    sim.disc.reinit_vector(v0);
    if (!scene.time.quasi_static)
      sim.disc.interpolate(scene.initial.velocity, v0);
    integrator->set_initial_state(u0, v0);
  }

  // Advances, records and writes one step; false when the run failed.
  template <int dim>
  bool
  SceneRun<dim>::take_step()
  {
    const StepReport report = integrator->advance();
    log_iterations(report);
    progress->clear(); // the step's lines go above it
    for (const auto &f : report.failures)
      out << "      retry: " << f << '\n';
    if (!report.accepted)
      {
        record_failure(report);
        return false;
      }
    ++step;
    StepStatistics row = statistics_of(report);
    if (step == options.history_step)
      for (const auto &it : report.minimizer.history)
        result.history.push_back(it.gradient_norm);
    sim.measure(integrator->displacement(), integrator->velocity(), row);
    if (sim.contact)
      sim.contact->adapt_stiffness(row.min_obstacle_distance);
    if (sim.surface_contact)
      sim.surface_contact->adapt_stiffness(row.min_surface_distance);
    row.wall_seconds = elapsed();
    record(row);
    print_step(row);
    progress->update(row.time, step - first_step);

    const bool last = integrator->finished();
    const bool due = scene.output.time_interval > 0 ?
                       integrator->at_stop_time() :
                       scene.output.interval > 0 &&
                         step % scene.output.interval == 0;
    if (due || last)
      {
        dealii::TimerOutput::Scope scope(timer, "output");
        writer->write(step, row.time, integrator->displacement(),
                      integrator->velocity());
        if (sim.surface_contact)
          write_surface(step);
        last_written = step;
      }
    return true;
  }

  // The run stops: count the failed step's work and say why.
  template <int dim>
  void
  SceneRun<dim>::record_failure(const StepReport &report)
  {
    for (const auto &attempt : report.failed_attempts)
      {
        result.failed_step_iterations += attempt.iterations;
        result.failed_step_energy_evaluations += attempt.energy_evaluations;
        result.failed_step_hessian_evaluations +=
          attempt.hessian_evaluations;
      }
    result.success = false;
    std::ostringstream why;
    why << "step " << step + 1 << " at t = " << report.time
        << " failed at the minimum time step: " << report.minimizer.reason;
    result.failure = why.str();
  }

  // The statistics row of an accepted step, work of retries included.
  template <int dim>
  StepStatistics
  SceneRun<dim>::statistics_of(const StepReport &report) const
  {
    StepStatistics row;
    row.step                  = step;
    row.time                  = report.time;
    row.time_step             = report.time_step;
    row.newton_iterations     = report.minimizer.iterations;
    row.linear_iterations     = report.minimizer.linear_iterations;
    row.retries               = report.retries;
    row.rejections            = report.rejections;
    row.integrator_fallback   = report.fallback;
    row.error_estimate        = report.error_estimate;
    row.energy_evaluations    = report.minimizer.energy_evaluations;
    row.hessian_evaluations   = report.minimizer.hessian_evaluations;
    row.failed_iterations     = report.failed_iterations;
    row.projected_fallbacks   = report.minimizer.projected_fallbacks;
    row.regularized_fallbacks = report.minimizer.regularized_fallbacks;
    row.gradient_fallbacks    = report.minimizer.gradient_fallbacks;
    row.feasibility_cuts      = report.minimizer.feasibility_cuts;
    row.converged             = !report.minimizer.budget_exhausted;
    for (const auto &attempt : report.failed_attempts)
      {
        row.energy_evaluations += attempt.energy_evaluations;
        row.hessian_evaluations += attempt.hessian_evaluations;
        row.projected_fallbacks += attempt.projected_fallbacks;
        row.regularized_fallbacks += attempt.regularized_fallbacks;
        row.gradient_fallbacks += attempt.gradient_fallbacks;
        row.feasibility_cuts += attempt.feasibility_cuts;
      }
    row.gradient_norm       = report.minimizer.gradient_norm;
    row.max_step_over_dt    = report.minimizer.max_step_over_dt;
    row.potential_start     = report.potential_start;
    row.potential_predictor = report.potential_predictor;
    row.potential_final     = report.minimizer.final_energy;
    row.negative_eigenvalues = report.minimizer.negative_eigenvalues;
    row.smallest_eigenvalue  = report.minimizer.smallest_eigenvalue;
    row.saddle_escapes       = report.minimizer.saddle_escapes;
    return row;
  }

  // The final displacement at the points a comparison asked for.
  template <int dim>
  void
  SceneRun<dim>::sample_final_state()
  {
    if (options.sample_points.empty())
      return;
    std::vector<dealii::Point<dim>> points;
    for (std::size_t i = 0; i + dim <= options.sample_points.size();
         i += dim)
      {
        dealii::Point<dim> p;
        for (unsigned int d = 0; d < dim; ++d)
          p[d] = options.sample_points[i + d];
        points.push_back(p);
      }
    VectorType ghosted;
    sim.disc.reinit_ghosted_vector(ghosted);
    ghosted = integrator->displacement();
    dealii::Utilities::MPI::RemotePointEvaluation<dim> cache;
    const auto values = dealii::VectorTools::point_values<dim>(
      sim.disc.mapping, sim.disc.dof_handler, ghosted, points, cache);
    for (const auto &v : values)
      for (unsigned int d = 0; d < dim; ++d)
        result.samples.push_back(v[d]);
  }

  template class SceneRun<2>;
  template class SceneRun<3>;

  namespace
  {
    template <int dim>
    RunResult
    run(const Scene &scene, MPI_Comm comm, const RunOptions &options)
    {
      SceneRun<dim> scene_run(scene, comm, options);
      return scene_run.execute();
    }
  } // namespace

  void
  stop_on_signals()
  {
    std::signal(SIGINT, request_stop);
    std::signal(SIGTERM, request_stop);
  }

  std::string
  validate_scene(const Scene &scene, MPI_Comm communicator)
  {
    if (scene.dimension == 2)
      return mesh_line(Simulation<2>(scene, communicator).disc);
    return mesh_line(Simulation<3>(scene, communicator).disc);
  }

  RunResult
  run_scene(const Scene      &scene,
            MPI_Comm          communicator,
            const RunOptions &options)
  {
    return scene.dimension == 2 ? run<2>(scene, communicator, options) :
                                  run<3>(scene, communicator, options);
  }
} // namespace vbe
