#pragma once

#include <vbe/fem/discretization.h>

#include <mpi.h>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace vbe
{
  /**
   * @brief What a run must know to continue after step @p step exactly as
   * if it had never stopped: the integrator's time and next dt, the output
   * series so far, the length of each CSV at this step, the wall clock.
   * x_n, v_n and the integrator's history vectors travel beside it, one
   * file per rank; its scalars are in term_state.
   */
  struct CheckpointState
  {
    unsigned int step         = 0;
    unsigned int last_written = 0; // the last step with a VTU frame
    double       time         = 0.0;
    double       time_step    = 0.0; // the dt the next step starts with
    double       wall_seconds = 0.0; // of the run up to this step
    /** Files of the output folder and their size in bytes at this step. */
    std::vector<std::pair<std::string, std::uintmax_t>> csv_bytes;
    /** The solution.pvd records: (time, file name). */
    std::vector<std::pair<double, std::string>> frames;
    /** State of energy terms that changes from step to step (the contact
     * barrier's adapted stiffness): (name, value). */
    std::vector<std::pair<std::string, double>> term_state;
  };

  /**
   * What must not change between a checkpoint and its resume: the scene
   * (its effective text, overrides included), the mesh file's bytes, the
   * number of ranks and, per rank, the owned degrees of freedom (the mesh
   * and its partition are rebuilt from the scene, deterministically, and
   * this proves it).
   */
  struct CheckpointIdentity
  {
    std::uint64_t                   scene_hash = 0;
    std::uint64_t                   mesh_hash  = 0; // 0: generated mesh
    unsigned int                    n_ranks    = 1;
    dealii::types::global_dof_index n_dofs     = 0;
    std::uint64_t                   n_cells    = 0;
  };

  /**
   * The fingerprint of a scene's canonical settings (Scene::settings)
   * without the entries a resumed run may change: Output / Directory,
   * Quiet, Checkpoint interval, Checkpoint wall interval and Time / End
   * time (a run can be continued beyond its first end).
   */
  std::uint64_t
  settings_fingerprint(const std::string &settings);

  /** 64-bit FNV-1a of @p bytes (fast, stable across machines). */
  std::uint64_t
  fingerprint(const std::string &bytes);

  /** The fingerprint of a file's bytes; 0 if it cannot be read. */
  std::uint64_t
  file_fingerprint(const std::string &path);

  /** Folder of the checkpoints of the run writing into @p output_directory. */
  std::string
  checkpoint_folder(const std::string &output_directory);

  /**
   * Writes checkpoint-SSSSSS (S = state.step) under
   * checkpoint_folder(@p output_directory): each rank its owned entries of
   * @p vectors (x_n, v_n, then the integrator's history) with their global
   * indices, rank 0 the state. It is built
   * as "<name>.partial" and renamed when every rank's file is whole, so a
   * kill at any moment leaves the previous checkpoints usable; all but the
   * newest @p keep are then removed. Collective; throws OutputError on
   * every rank if any rank cannot write.
   */
  void
  write_checkpoint(const std::string        &output_directory,
                   const CheckpointState    &state,
                   const CheckpointIdentity &identity,
                   const dealii::IndexSet   &owned_dofs,
                   const std::vector<const VectorType *> &vectors,
                   MPI_Comm                  comm,
                   unsigned int              keep = 2);

  /**
   * The checkpoint named by @p path: a checkpoint folder itself, or an
   * output folder (its newest whole checkpoint). Throws InputError.
   */
  std::string
  find_checkpoint(const std::string &path);

  /**
   * Reads checkpoint @p folder into @p vectors (owned vectors of the
   * current discretization, as many as it was written with) and returns its state, after checking
   * @p identity and the owned dofs against what it was written with and
   * that every CSV of @p output_directory is still at least as long as at
   * the checkpoint. Collective; every failure is an InputError (the same
   * on every rank) naming the file and the reason.
   */
  CheckpointState
  read_checkpoint(const std::string        &folder,
                  const std::string        &output_directory,
                  const CheckpointIdentity &identity,
                  const dealii::IndexSet   &owned_dofs,
                  const std::vector<VectorType *> &vectors,
                  MPI_Comm                  comm);
} // namespace vbe
