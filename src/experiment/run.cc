#include <vbe/energy/contact_term.h>
#include <vbe/energy/dead_load_terms.h>
#include <vbe/energy/elastic_term.h>
#include <vbe/energy/friction_term.h>
#include <vbe/energy/gravity_term.h>
#include <vbe/energy/incremental_potential.h>
#include <vbe/energy/inertia_term.h>
#include <vbe/experiment/run.h>
#include <vbe/fem/discretization.h>
#include <vbe/io/checkpoint.h>
#include <vbe/io/csv_writer.h>
#include <vbe/io/exact_error.h>
#include <vbe/io/output_error.h>
#include <vbe/io/probes.h>
#include <vbe/io/solution_writer.h>
#include <vbe/material/material_registry.h>
#include <vbe/base/input_error.h>
#include <vbe/solvers/nonlinear/kinsol_minimizer.h>
#include <vbe/solvers/nonlinear/newton.h>
#include <vbe/solvers/nonlinear/rol_minimizer.h>
#include <vbe/time/time_integrator.h>

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/multithread_info.h>
#include <deal.II/base/timer.h>
#include <deal.II/numerics/vector_tools_evaluate.h>
#include <deal.II/base/mpi_remote_point_evaluation.h>

#include <chrono>
#include <csignal>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <optional>
#include <sstream>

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

    using Clock = std::chrono::steady_clock;

    double
    seconds_since(const Clock::time_point start)
    {
      return std::chrono::duration<double>(Clock::now() - start).count();
    }

    /** Everything a scene needs, built and checked before any output. */
    template <int dim>
    struct Simulation
    {
      Simulation(const Scene &scene, MPI_Comm comm)
        : scene(scene)
        , disc(discretization_settings(scene), comm)
        , potential(disc)
        , energies(disc)
        , kinetic(disc)
        , probes(disc, scene.output.probe_points, scene.file)
      {
        std::map<dealii::types::material_id, std::shared_ptr<const Material<dim>>>
                                                     models;
        std::map<dealii::types::material_id, double> densities;
        for (const auto &m : scene.materials)
          {
            models[m.id]    = create_material<dim>(m.model, m.constants);
            densities[m.id] = m.constants.density;
          }
        elastic = std::make_shared<ElasticTerm<dim>>(models);

        // Model only what the scene needs: each term only if it is there.
        potential.add_term(elastic);
        energies.add_term(elastic);
        if (!scene.time.quasi_static)
          {
            inertia = std::make_shared<InertiaTerm<dim>>(
              disc, densities, scene.discretization.lumped_mass);
            potential.add_term(inertia);
          }
        if (scene.loads.has_gravity())
          {
            dealii::Tensor<1, dim> g;
            for (unsigned int d = 0; d < dim; ++d)
              g[d] = scene.loads.gravity[d];
            gravity = std::make_shared<GravityTerm<dim>>(g, densities);
            potential.add_term(gravity);
            energies.add_term(gravity);
          }
        add_dead_loads();
        if (scene.contact.active())
          {
            double stiffest = 0.0;
            for (const auto &m : scene.materials)
              stiffest = std::max(stiffest, m.constants.youngs_modulus);
            contact = std::make_shared<ContactTerm<dim>>(disc, scene.contact,
                                                         stiffest);
            check_initial_contact();
            potential.add_term(contact);
            energies.add_term(contact);
            if (scene.contact.friction_coefficient > 0)
              {
                // Dissipation: in E_n, not among the stored energies.
                friction = std::make_shared<FrictionTerm<dim>>(
                  disc, contact, scene.contact.friction_coefficient,
                  scene.contact.friction_velocity);
                potential.add_term(friction);
              }
          }
        // 1/2 v^T M v is the inertia term with dt = 1 and chi = 0.
        auto kinetic_term = std::make_shared<InertiaTerm<dim>>(
          disc, densities, scene.discretization.lumped_mass);
        VectorType zero;
        disc.reinit_vector(zero);
        kinetic_term->set_step(1.0, zero);
        kinetic.add_term(kinetic_term);

        // The condensed mass matrix, for Newton's H + w M fallback: the
        // Hessian of 1/2 v^T M v.
        disc.reinit_matrix(mass_matrix);
        VectorType unused_gradient;
        disc.reinit_vector(unused_gradient);
        kinetic.evaluate(zero, EvaluationLevel::hessian, &unused_gradient,
                         &mass_matrix);

        convergence.test               = scene.nonlinear.convergence_test;
        convergence.tolerance          = scene.nonlinear.tolerance;
        convergence.absolute_tolerance = scene.nonlinear.absolute_tolerance;
        convergence.length_scale       = disc.body_size();
        if (!scene.output.exact_displacement.empty())
          exact_error = std::make_unique<ExactSolutionError<dim>>(
            disc, scene.output.exact_displacement);
      }

      const Scene                           &scene;
      Discretization<dim>                    disc;
      IncrementalPotential<dim>              potential; // E_n
      IncrementalPotential<dim>              energies;  // W and gravity
      IncrementalPotential<dim>              kinetic;   // 1/2 v^T M v
      Probes<dim>                            probes;
      std::shared_ptr<ElasticTerm<dim>>      elastic;
      std::shared_ptr<InertiaTerm<dim>>      inertia;
      std::shared_ptr<GravityTerm<dim>>      gravity;
      /** Body force, traction, pressure: those the scene declares. */
      std::vector<std::shared_ptr<DeadLoadTerm<dim>>> dead_loads;
      std::shared_ptr<ContactTerm<dim>>      contact; // if obstacles
      std::shared_ptr<FrictionTerm<dim>>     friction; // if mu > 0

      ConvergenceTest                        convergence;
      MatrixType                             mass_matrix;
      std::unique_ptr<ExactSolutionError<dim>> exact_error; // if given

      // A body that starts inside an obstacle has no feasible state to
      // start from: bad input, found before anything is written.
      void
      check_initial_contact() const
      {
        VectorType u0;
        disc.reinit_vector(u0);
        disc.interpolate(scene.initial.displacement, u0);
        disc.apply_boundary_values(0.0, u0);
        const ContactMeasure m = contact->measure(u0);
        if (m.n_nodes == 0)
          throw InputError(scene.file, "Contact/Boundary ids",
                           "no boundary face of the body has these ids");
        if (!(m.min_distance > 0))
          throw InputError(scene.file, "Contact/Obstacles",
                           "the body starts inside an obstacle (a surface node "
                           "is " + std::to_string(-m.min_distance) +
                             " m inside or on it at t = 0)");
      }

      void
      add_dead_loads()
      {
        const auto &loads     = scene.loads;
        const bool  with_time = loads.time_dependent();
        if (loads.has_body_force())
          dead_loads.push_back(std::make_shared<BodyForceTerm<dim>>(
            disc, loads.body_force, with_time));
        using Kind = typename SurfaceLoadTerm<dim>::Kind;
        if (!loads.traction.boundary_ids.empty())
          dead_loads.push_back(std::make_shared<SurfaceLoadTerm<dim>>(
            disc, Kind::traction, loads.traction.boundary_ids,
            loads.traction.expressions, with_time));
        if (!loads.pressure.boundary_ids.empty())
          dead_loads.push_back(std::make_shared<SurfaceLoadTerm<dim>>(
            disc, Kind::pressure, loads.pressure.boundary_ids,
            loads.pressure.expressions, with_time));
        for (const auto &load : dead_loads)
          {
            potential.add_term(load);
            energies.add_term(load);
          }
      }

      void
      measure(const VectorType &u, const VectorType &v, StepStatistics &row)
      {
        const PotentialValue e = energies.evaluate(u, EvaluationLevel::value);
        // energies holds elastic, [gravity], the dead loads, [barrier].
        const std::size_t n_terms = e.term_values.size() - (contact ? 1 : 0);
        row.elastic_energy       = e.term_values[0];
        row.gravitational_energy = gravity ? e.term_values[1] : 0.0;
        row.load_energy          = 0.0;
        for (std::size_t t = gravity ? 2 : 1; t < n_terms; ++t)
          row.load_energy += e.term_values[t];
        if (contact)
          {
            row.barrier_energy      = e.term_values.back();
            const ContactMeasure cm = contact->measure(u);
            row.min_distance        = cm.min_distance;
            row.contact_force       = cm.force;
          }
        row.kinetic_energy =
          inertia ? kinetic.evaluate(v, EvaluationLevel::value).value : 0.0;
        row.total_energy = row.elastic_energy + row.gravitational_energy +
                           row.load_energy + row.barrier_energy +
                           row.kinetic_energy;
        row.min_J = e.min_J;
        if (exact_error)
          row.exact_l2_error = (*exact_error)(u, row.time);
      }
    };

    std::vector<std::string>
    statistics_columns()
    {
      return {"step", "time", "dt", "newton_iterations", "linear_iterations",
              "retries", "gradient_norm", "max_step_over_dt", "elastic_energy",
              "kinetic_energy", "gravitational_energy", "load_energy",
              "barrier_energy", "total_energy", "min_distance", "contact_force",
              "potential_start", "potential_predictor", "potential_final",
              "min_J", "exact_l2_error", "converged", "energy_evaluations",
              "hessian_evaluations", "projected_fallbacks",
              "regularized_fallbacks", "gradient_fallbacks",
              "feasibility_cuts", "wall_seconds"};
    }

    std::vector<std::string>
    statistics_cells(const StepStatistics &s)
    {
      using N = CsvWriter;
      return {std::to_string(s.step), N::number(s.time), N::number(s.time_step),
              std::to_string(s.newton_iterations),
              std::to_string(s.linear_iterations), std::to_string(s.retries),
              N::number(s.gradient_norm), N::number(s.max_step_over_dt),
              N::number(s.elastic_energy), N::number(s.kinetic_energy),
              N::number(s.gravitational_energy), N::number(s.load_energy),
              N::number(s.barrier_energy), N::number(s.total_energy),
              N::number(s.min_distance), N::number(s.contact_force),
              N::number(s.potential_start), N::number(s.potential_predictor),
              N::number(s.potential_final), N::number(s.min_J),
              N::number(s.exact_l2_error),
              s.converged ? "1" : "0", std::to_string(s.energy_evaluations),
              std::to_string(s.hessian_evaluations),
              std::to_string(s.projected_fallbacks),
              std::to_string(s.regularized_fallbacks),
              std::to_string(s.gradient_fallbacks),
              std::to_string(s.feasibility_cuts), N::number(s.wall_seconds)};
    }

    /** The scene's thread count for the run, the previous one after. */
    class ThreadLimit
    {
    public:
      explicit ThreadLimit(const unsigned int n)
        : previous(dealii::MultithreadInfo::n_threads())
      {
        if (n > 0)
          dealii::MultithreadInfo::set_thread_limit(n);
      }
      ~ThreadLimit()
      {
        dealii::MultithreadInfo::set_thread_limit(previous);
      }

    private:
      const unsigned int previous;
    };

    /** One run of a scene, in named phases: everything is checked before
     * anything is written, then steps are taken and recorded. */
    template <int dim>
    class SceneRun
    {
    public:
      SceneRun(const Scene &scene, MPI_Comm comm, const RunOptions &options)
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
        if (!options.resume_from.empty())
          load_checkpoint(); // checked whole before anything is touched
        prepare_output_directory(); // only now, with the scene known good
        minimizer  = make_minimizer();
        integrator = std::make_unique<TimeIntegrator<dim>>(
          scene.time, scene.nonlinear.initial_guess, sim.disc, sim.potential,
          sim.inertia, *minimizer,
          !scene.boundary.prescribed_ids.empty() || scene.loads.time_dependent() ||
            scene.contact.moving());
        std::vector<std::shared_ptr<TimeDependentTerm<dim>>> timed(
          sim.dead_loads.begin(), sim.dead_loads.end());
        if (sim.contact)
          timed.push_back(sim.contact);
        if (sim.friction)
          timed.push_back(sim.friction); // after the contact: same time
        integrator->follow_time(timed);
        if (resumed)
          integrator->restore_state(resumed->u, resumed->v,
                                    resumed->state.time,
                                    resumed->state.time_step);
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

      RunResult
      execute()
      {
        result.planned_steps = static_cast<unsigned int>(
          std::ceil(scene.time.end_time / scene.time.time_step - 1e-9));
        if (resumed)
          print_header();
        else
          record_initial_state();
        resumed.reset(); // its vectors are the integrator's now
        result.success = true;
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
        result.wall_seconds = elapsed();
        result.section_seconds =
          timer.get_summary_data(dealii::TimerOutput::total_wall_time);
        sample_final_state();
        report_end();
        return result;
      }

    private:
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
      std::unique_ptr<Minimizer<dim>>       minimizer;
      std::unique_ptr<TimeIntegrator<dim>>  integrator;
      std::unique_ptr<SolutionWriter<dim>>  writer;
      CsvWriter                             statistics, probes, iterations;
      RunResult                             result;
      unsigned int                          step         = 0;
      unsigned int                          last_written = 0;
      /** A checkpoint being resumed from, until its state is handed on. */
      struct Resumed
      {
        std::string     folder;
        CheckpointState state;
        VectorType      u, v;
      };
      std::optional<Resumed> resumed;
      CheckpointIdentity     identity;
      double                 wall_offset = 0.0; // wall time before a resume
      Clock::time_point      last_checkpoint = Clock::now();
      unsigned int           last_checkpoint_step = 0;

      // Wall time of the whole run, the part before a resume included.
      double
      elapsed() const
      {
        return wall_offset + seconds_since(start);
      }

      // What a checkpoint of this run must match, fixed at its start: the
      // mesh file is read once, and a file edited during the run cannot
      // pass for the one the run was built from.
      CheckpointIdentity
      make_identity() const
      {
        CheckpointIdentity id;
        id.scene_hash = settings_fingerprint(scene.settings);
        id.mesh_hash  = scene.mesh.source == "file" ?
                          file_fingerprint(scene.mesh.file) :
                          0;
        id.n_ranks = dealii::Utilities::MPI::n_mpi_processes(comm);
        id.n_dofs  = sim.disc.dof_handler.n_dofs();
        id.n_cells = sim.disc.triangulation.n_global_active_cells();
        return id;
      }

      // Reads and checks the checkpoint to resume from (InputError).
      void
      load_checkpoint()
      {
        Resumed r;
        r.folder = find_checkpoint(options.resume_from);
        sim.disc.reinit_vector(r.u);
        sim.disc.reinit_vector(r.v);
        r.state = read_checkpoint(r.folder, dir, identity,
                                  sim.disc.dof_handler.locally_owned_dofs(),
                                  r.u, r.v, comm);
        if (sim.contact)
          {
            std::map<std::string, double> saved(r.state.term_state.begin(),
                                                r.state.term_state.end());
            if (saved.count("barrier_stiffness") == 0)
              throw InputError(r.folder, "--resume",
                               "the checkpoint has no barrier stiffness");
            sim.contact->restore_stiffness(saved["barrier_stiffness"],
                                           saved["previous_min_distance"]);
          }
        step                 = r.state.step;
        last_written         = r.state.last_written;
        last_checkpoint_step = r.state.step;
        wall_offset          = r.state.wall_seconds;
        resumed              = std::move(r);
      }

      // The state after this step, for a run to continue from; what the
      // minimizer reuses is dropped, so that this run goes on as a resumed
      // one would.
      void
      checkpoint()
      {
        dealii::TimerOutput::Scope scope(timer, "checkpoint");
        CheckpointState state;
        state.step         = step;
        state.last_written = last_written;
        state.time         = integrator->time();
        state.time_step    = integrator->next_time_step();
        state.wall_seconds = elapsed();
        state.frames       = writer->series();
        const auto base    = [&](const CsvWriter &csv) {
          return std::filesystem::path(csv.path()).filename().string();
        };
        state.csv_bytes = {{base(statistics), statistics.size()},
                           {base(probes), probes.size()}};
        if (!scene.nonlinear.iteration_log.empty())
          state.csv_bytes.emplace_back(base(iterations), iterations.size());
        if (sim.contact)
          state.term_state = {
            {"barrier_stiffness", sim.contact->stiffness()},
            {"previous_min_distance", sim.contact->previous_min_distance()}};
        write_checkpoint(dir, state, identity,
                         sim.disc.dof_handler.locally_owned_dofs(),
                         integrator->displacement(), integrator->velocity(),
                         comm);
        minimizer->forget_reused_state();
        last_checkpoint      = Clock::now();
        last_checkpoint_step = step;
      }

      void
      stop_by_signal(const int signal)
      {
        result.success = false;
        std::ostringstream why;
        why << "stopped by " << (signal == SIGINT ? "SIGINT" : "SIGTERM")
            << " after step " << step << " at t = " << integrator->time()
            << "; the outputs up to this step are whole";
        if (last_written != step)
          {
            writer->write(step, integrator->time(), integrator->displacement(),
                          integrator->velocity()); // the last state, a frame
            last_written = step;
          }
        if (last_checkpoint_step != step)
          checkpoint();
        const unsigned int n_ranks = dealii::Utilities::MPI::n_mpi_processes(comm);
        why << "; continue with: "
            << (n_ranks > 1 ? "mpirun -np " + std::to_string(n_ranks) + " " :
                              std::string())
            << "vbe run " << scene.file << " --resume " << dir
            << " (and the same --set options)";
        result.failure = why.str();
      }

      // An unwritable or full output folder is bad input, found before
      // the first step; every rank reaches the same verdict.
      void
      prepare_output_directory()
      {
        std::string failure;
        if (root)
          try
            {
              std::filesystem::create_directories(dir);
              remove_later_outputs(resumed ? resumed->state.step : 0, !resumed);
              write_whole_file(dir + "/parameters.prm",
                               [&](std::ostream &out) { out << scene.text; });
            }
          catch (const std::exception &e)
            {
              failure = e.what();
            }
        failure = failure_on_any_rank(failure, comm, "rank 0 cannot write there");
        if (!failure.empty())
          throw InputError(scene.file, "Output/Directory", failure);
      }

      // A fresh run removes a previous run's frames and checkpoints; a
      // resumed one those after its checkpoint (of the run it continues).
      void
      remove_later_outputs(const unsigned int after_step, const bool fresh)
      {
        namespace fs = std::filesystem;
        // The step of "solution-12345..." or "checkpoint-012345...".
        const auto step_of = [](const std::string &name, const std::string &prefix) {
          return std::strtoull(name.c_str() + prefix.size(), nullptr, 10);
        };
        for (const auto &entry : fs::directory_iterator(dir))
          {
            const std::string name = entry.path().filename().string();
            if (name.rfind("solution-", 0) == 0 &&
                (fresh || step_of(name, "solution-") > after_step))
              fs::remove(entry.path());
          }
        const fs::path checkpoints = checkpoint_folder(dir);
        if (fresh)
          fs::remove_all(checkpoints);
        else if (fs::is_directory(checkpoints))
          for (const auto &entry : fs::directory_iterator(checkpoints))
            {
              const std::string name = entry.path().filename().string();
              if (name.find(".partial") != std::string::npos ||
                  step_of(name, "checkpoint-") > after_step)
                fs::remove_all(entry.path());
            }
      }

      // Stops every rank together when a CSV row could not be written.
      void
      check_outputs()
      {
        std::string failure;
        for (const CsvWriter *csv : {&statistics, &probes, &iterations})
          if (!csv->good())
            failure = "cannot write " + csv->path() +
                      " (disk full or directory not writable)";
        failure = failure_on_any_rank(failure, comm,
                                      "rank 0 could not write a CSV row");
        if (!failure.empty())
          throw OutputError(failure);
      }

      std::unique_ptr<Minimizer<dim>>
      make_minimizer()
      {
        LinearProblemSize size;
        size.dimension = dim;
        size.degree    = scene.discretization.fe_degree;
        size.n_dofs    = sim.disc.dof_handler.n_dofs();
        size.n_ranks   = dealii::Utilities::MPI::n_mpi_processes(comm);
        linear = resolve_linear_solver(scene.linear, size);
        MultigridData multigrid;
        if (linear.preconditioner == "amg" || linear.preconditioner == "pmg")
          multigrid.rigid_body_modes = sim.disc.rigid_body_modes();
        if (linear.preconditioner == "pmg" && size.degree >= 2)
          multigrid.coarse_level = make_linear_coarse_level(sim.disc);
        if (scene.nonlinear.backend == "kinsol")
          return std::make_unique<KinsolMinimizer<dim>>(
            scene.nonlinear, linear, sim.convergence, multigrid, &timer);
        if (scene.nonlinear.backend == "rol")
          return std::make_unique<RolMinimizer<dim>>(
            scene.nonlinear, linear, sim.convergence, multigrid, &timer);
        return std::make_unique<NewtonMinimizer<dim>>(
          scene.nonlinear, linear, sim.convergence, multigrid,
          &sim.mass_matrix, &timer);
      }

      void
      set_initial_state()
      {
        VectorType u0, v0;
        sim.disc.reinit_vector(u0);
        sim.disc.reinit_vector(v0);
        sim.disc.interpolate(scene.initial.displacement, u0);
        sim.disc.apply_boundary_values(0.0, u0);
        if (!scene.time.quasi_static)
          sim.disc.interpolate(scene.initial.velocity, v0);
        integrator->set_initial_state(u0, v0);
      }

      void
      open_outputs()
      {
        writer = std::make_unique<SolutionWriter<dim>>(dir, sim.disc,
                                                       *sim.elastic);
        std::vector<std::string> probe_columns = {"step", "time", "probe"};
        for (unsigned int d = 0; d < dim; ++d)
          probe_columns.push_back(std::string("u") + "xyz"[d]);
        const std::vector<std::string> iteration_columns = {
          "step", "attempt", "iteration", "energy", "gradient_norm",
          "step_length", "max_step", "linear_iterations", "direction",
          "energy_noise"};
        // A resumed run continues each file after its checkpoint's rows.
        const auto open = [&](const std::string              &name,
                              const std::vector<std::string> &columns) {
          const std::string path = dir + "/" + name;
          if (!resumed)
            return CsvWriter(path, columns, root);
          for (const auto &[file, bytes] : resumed->state.csv_bytes)
            if (file == name)
              return CsvWriter::resume(path, columns.size(), root, bytes);
          throw OutputError("the checkpoint has no rows of " + path);
        };
        statistics = open("statistics.csv", statistics_columns());
        probes     = open("probes.csv", probe_columns);
        if (!scene.nonlinear.iteration_log.empty())
          iterations = open(scene.nonlinear.iteration_log, iteration_columns);
      }

      // One row of statistics.csv and of probes.csv per accepted state.
      void
      record(const StepStatistics &row)
      {
        if (options.keep_steps)
          result.steps.push_back(row);
        statistics.row(statistics_cells(row));
        const auto          values = sim.probes.evaluate(integrator->displacement());
        std::vector<double> flat;
        for (std::size_t k = 0; k < values.size(); ++k)
          {
            std::vector<std::string> cells = {std::to_string(row.step),
                                              CsvWriter::number(row.time),
                                              std::to_string(k)};
            for (unsigned int d = 0; d < dim; ++d)
              {
                cells.push_back(CsvWriter::number(values[k][d]));
                flat.push_back(values[k][d]);
              }
            probes.row(cells);
          }
        if (options.keep_steps)
          result.probe_displacements.push_back(flat);
        check_outputs();
      }

      void
      record_initial_state()
      {
        StepStatistics initial;
        sim.measure(integrator->displacement(), integrator->velocity(), initial);
        initial.wall_seconds = elapsed();
        record(initial);
        {
          dealii::TimerOutput::Scope scope(timer, "output");
          writer->write(0, 0.0, integrator->displacement(),
                        integrator->velocity());
        }
        print_header();
      }

      void
      print_header()
      {
        if (resumed)
          out << "vbe: resumed from " << resumed->folder << " (step " << step
              << ", t = " << integrator->time() << ")\n";
        out << "vbe: " << scene.file << ", " << dim << "D, "
            << sim.disc.triangulation.n_global_active_cells() << " cells, "
            << sim.disc.dof_handler.n_dofs() << " dofs, "
            << dealii::Utilities::MPI::n_mpi_processes(comm) << " rank(s) x "
            << dealii::MultithreadInfo::n_threads() << " thread(s), linear solver "
            << linear.solver
            << (linear.solver == "cg" || linear.solver == "gmres" ?
                  "+" + linear.preconditioner :
                  std::string())
            << (scene.linear.solver == "auto" ? " (auto)" : "") << "\n"
            << " step       time         dt  its  lin        |grad|"
               "        energy    min J  wall s\n";
      }

      void
      log_iterations(const StepReport &report)
      {
        const auto log_attempt = [&](const MinimizerReport &attempt,
                                     const unsigned int     k) {
          for (const auto &it : attempt.history)
            iterations.row(
              {std::to_string(step + 1), std::to_string(k),
               std::to_string(it.iteration), CsvWriter::number(it.energy),
               CsvWriter::number(it.gradient_norm),
               CsvWriter::number(it.step_length),
               CsvWriter::number(it.max_step),
               std::to_string(it.linear_iterations), it.direction,
               CsvWriter::number(it.energy_noise)});
        };
        for (unsigned int k = 0; k < report.failed_attempts.size(); ++k)
          log_attempt(report.failed_attempts[k], k);
        log_attempt(report.minimizer, report.failed_attempts.size());
      }

      // The run stops: count the failed step's work and say why.
      void
      record_failure(const StepReport &report)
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
      StepStatistics
      statistics_of(const StepReport &report) const
      {
        StepStatistics row;
        row.step                  = step;
        row.time                  = report.time;
        row.time_step             = report.time_step;
        row.newton_iterations     = report.minimizer.iterations;
        row.linear_iterations     = report.minimizer.linear_iterations;
        row.retries               = report.retries;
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
        return row;
      }

      void
      print_step(const StepStatistics &row)
      {
        out << std::setw(5) << step << std::scientific << std::setprecision(3)
            << std::setw(11) << row.time << std::setw(11) << row.time_step
            << std::setw(5) << row.newton_iterations << std::setw(5)
            << row.linear_iterations << std::setw(14) << row.gradient_norm
            << std::setw(14) << row.total_energy << std::fixed
            << std::setprecision(3) << std::setw(9) << row.min_J
            << std::setprecision(2) << std::setw(8) << row.wall_seconds
            << '\n';
      }

      // Advances, records and writes one step; false when the run failed.
      bool
      take_step()
      {
        const StepReport report = integrator->advance();
        log_iterations(report);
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
          sim.contact->adapt_stiffness(row.min_distance);
        row.wall_seconds = elapsed();
        record(row);
        print_step(row);

        const bool last = integrator->finished();
        if ((scene.output.interval > 0 && step % scene.output.interval == 0) ||
            last)
          {
            dealii::TimerOutput::Scope scope(timer, "output");
            writer->write(step, row.time, integrator->displacement(),
                          integrator->velocity());
            last_written = step;
          }
        return true;
      }

      // The final displacement at the points a comparison asked for.
      void
      sample_final_state()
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

      void
      report_end()
      {
        timer.print_summary();
        if (root)
          std::ofstream(dir + "/timings.txt") << timing_text.str();
        out << timing_text.str();
        if (!result.success)
          out << "vbe: " << result.failure << '\n';
        out << "vbe: output in " << dir
            << "/ (open solution.pvd in ParaView)\n";
      }
    };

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

  void
  validate_scene(const Scene &scene, MPI_Comm communicator)
  {
    if (scene.dimension == 2)
      {
        const Simulation<2> checked(scene, communicator);
      }
    else
      {
        const Simulation<3> checked(scene, communicator);
      }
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
