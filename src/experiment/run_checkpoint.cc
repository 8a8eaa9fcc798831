#include <vbe/base/input_error.h>
#include <vbe/experiment/scene_run.h>

#include <deal.II/base/mpi.h>

#include <csignal>
#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

// The checkpoint glue of a run: what a checkpoint must match, reading one
// to resume from, writing one, and the stop that a signal asks for.

namespace vbe
{
  // What a checkpoint of this run must match, fixed at its start: the
  // mesh file is read once, and a file edited during the run cannot
  // pass for the one the run was built from.
  template <int dim>
  CheckpointIdentity
  SceneRun<dim>::make_identity() const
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

  namespace
  {
    // A barrier's adaptive kappa and the smallest distance it adapts
    // from, under names with @p prefix (the obstacles' and the surfaces'
    // terms have the same state).
    template <typename BarrierTerm>
    void
    save_barrier_stiffness(const BarrierTerm &term, const std::string &prefix,
                           std::vector<std::pair<std::string, double>> &state)
    {
      state.emplace_back(prefix + "barrier_stiffness", term.stiffness());
      state.emplace_back(prefix + "previous_min_distance",
                         term.previous_min_distance());
    }

    template <typename BarrierTerm>
    void
    restore_barrier_stiffness(BarrierTerm                         &term,
                              const std::map<std::string, double> &saved,
                              const std::string                   &prefix,
                              const std::string                   &folder)
    {
      const auto kappa    = saved.find(prefix + "barrier_stiffness");
      const auto distance = saved.find(prefix + "previous_min_distance");
      if (kappa == saved.end())
        throw InputError(folder, "--resume",
                         "the checkpoint has no " +
                           (prefix.empty() ? std::string() : std::string("surface ")) +
                           "barrier stiffness");
      term.restore_stiffness(kappa->second, distance == saved.end() ?
                                              0.0 :
                                              distance->second);
    }
  } // namespace

  // The integrator's scalars of a checkpoint (its vectors are read whole).
  template <int dim>
  void
  SceneRun<dim>::restore_time_scalars(Resumed                             &r,
                                      const std::map<std::string, double> &saved)
  {
    const auto value = [&](const std::string &name) {
      const auto found = saved.find(name);
      if (found == saved.end())
        throw InputError(r.folder, "--resume",
                         "the checkpoint has no " + name +
                           " (written by an older vbe)");
      return found->second;
    };
    r.history.time               = r.state.time;
    r.history.previous_time_step = value("time_previous_step");
    r.history.acceleration_time  = value("time_acceleration_time");
    r.history.has_acceleration   = value("time_has_acceleration") != 0.0;
    r.previous_error_ratio       = value("time_error_ratio");
  }

  // Reads and checks the checkpoint to resume from (InputError).
  template <int dim>
  void
  SceneRun<dim>::load_checkpoint()
  {
    Resumed r;
    r.folder = find_checkpoint(options.resume_from);
    const auto scheme = make_integration_scheme(
      sim.inertia ? scene.time.integrator : std::string("backward_euler"));
    const std::vector<VectorType *> vectors =
      checkpointed_vectors(*scheme, r.history);
    for (VectorType *vector : vectors)
      sim.disc.reinit_vector(*vector);
    r.state = read_checkpoint(r.folder, dir, identity,
                              sim.disc.dof_handler.locally_owned_dofs(),
                              vectors, comm);
    const std::map<std::string, double> saved(r.state.term_state.begin(),
                                              r.state.term_state.end());
    restore_time_scalars(r, saved);
    if (sim.contact)
      restore_barrier_stiffness(*sim.contact, saved, "", r.folder);
    if (sim.surface_contact)
      restore_barrier_stiffness(*sim.surface_contact, saved, "surface_",
                                r.folder);
    step                 = r.state.step;
    last_written         = r.state.last_written;
    last_checkpoint_step = r.state.step;
    wall_offset          = r.state.wall_seconds;
    resumed              = std::move(r);
  }

  // The state after this step, for a run to continue from; what the
  // minimizer reuses is dropped, so that this run goes on as a resumed
  // one would.
  template <int dim>
  void
  SceneRun<dim>::checkpoint()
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
    if (sim.surface_contact)
      state.csv_bytes.emplace_back(base(body_forces), body_forces.size());
    if (sim.contact_forces)
      state.csv_bytes.emplace_back(base(contact_forces), contact_forces.size());
    if (sim.contact)
      save_barrier_stiffness(*sim.contact, "", state.term_state);
    if (sim.surface_contact)
      save_barrier_stiffness(*sim.surface_contact, "surface_", state.term_state);
    const TimeHistory &history = integrator->history();
    state.term_state.emplace_back("time_previous_step",
                                  history.previous_time_step);
    state.term_state.emplace_back("time_acceleration_time",
                                  history.acceleration_time);
    state.term_state.emplace_back("time_has_acceleration",
                                  history.has_acceleration ? 1.0 : 0.0);
    state.term_state.emplace_back("time_error_ratio",
                                  integrator->previous_error_ratio());
    const auto vectors = checkpointed_vectors(integrator->scheme(), history);
    write_checkpoint(dir, state, identity,
                     sim.disc.dof_handler.locally_owned_dofs(), vectors,
                     comm);
    minimizer->forget_reused_state();
    last_checkpoint      = Clock::now();
    last_checkpoint_step = step;
  }

  template <int dim>
  void
  SceneRun<dim>::stop_by_signal(const int signal)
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

  template CheckpointIdentity SceneRun<2>::make_identity() const;
  template void SceneRun<2>::restore_time_scalars(
    Resumed &, const std::map<std::string, double> &);
  template void SceneRun<2>::load_checkpoint();
  template void SceneRun<2>::checkpoint();
  template void SceneRun<2>::stop_by_signal(int);
  template CheckpointIdentity SceneRun<3>::make_identity() const;
  template void SceneRun<3>::restore_time_scalars(
    Resumed &, const std::map<std::string, double> &);
  template void SceneRun<3>::load_checkpoint();
  template void SceneRun<3>::checkpoint();
  template void SceneRun<3>::stop_by_signal(int);
} // namespace vbe
