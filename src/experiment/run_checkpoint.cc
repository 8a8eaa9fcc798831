#include <vbe/base/input_error.h>
#include <vbe/experiment/scene_run.h>

#include <deal.II/base/mpi.h>

#include <csignal>
#include <filesystem>
#include <map>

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

  // Reads and checks the checkpoint to resume from (InputError).
  template <int dim>
  void
  SceneRun<dim>::load_checkpoint()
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
    if (sim.surface_contact)
      {
        std::map<std::string, double> saved(r.state.term_state.begin(),
                                            r.state.term_state.end());
        if (saved.count("surface_barrier_stiffness") == 0)
          throw InputError(r.folder, "--resume",
                           "the checkpoint has no surface barrier stiffness");
        sim.surface_contact->restore_stiffness(
          saved["surface_barrier_stiffness"],
          saved["surface_previous_min_distance"]);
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
    if (sim.contact)
      state.term_state = {
        {"barrier_stiffness", sim.contact->stiffness()},
        {"previous_min_distance", sim.contact->previous_min_distance()}};
    if (sim.surface_contact)
      {
        state.term_state.emplace_back("surface_barrier_stiffness",
                                      sim.surface_contact->stiffness());
        state.term_state.emplace_back(
          "surface_previous_min_distance",
          sim.surface_contact->previous_min_distance());
      }
    write_checkpoint(dir, state, identity,
                     sim.disc.dof_handler.locally_owned_dofs(),
                     integrator->displacement(), integrator->velocity(),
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
  template void SceneRun<2>::load_checkpoint();
  template void SceneRun<2>::checkpoint();
  template void SceneRun<2>::stop_by_signal(int);
  template CheckpointIdentity SceneRun<3>::make_identity() const;
  template void SceneRun<3>::load_checkpoint();
  template void SceneRun<3>::checkpoint();
  template void SceneRun<3>::stop_by_signal(int);
} // namespace vbe
