#pragma once

#include <vbe/scene/scene.h>

#include <mpi.h>

#include <string>
#include <vector>

namespace vbe
{
  /** One row of comparison.csv. */
  struct ComparisonRow
  {
    std::string  label;
    bool         success = false;
    std::string  failure;
    unsigned int converged_steps = 0, planned_steps = 0, retries = 0;
    double       wall_seconds = 0, assembly_seconds = 0, linear_seconds = 0;
    unsigned int iterations = 0, linear_iterations = 0;
    unsigned int energy_evaluations = 0, jacobian_setups = 0;
    double       l2_error     = -1; // mass-weighted RMS at the end time, m
    double       probe_error  = -1; // max over shared times and probes, m
    double       energy_error = -1; // relative, at the end time
  };

  /**
   * @brief `vbe compare`: runs the reference (Newton, tight tolerance,
   * optionally finer dt and mesh) and every variant of the scene, and
   * writes comparison.csv, comparison.md and comparison.png (via
   * scripts/plot_comparison.py) into the comparison directory. A variant
   * that fails stays in the table with its reason. Throws InputError before
   * running anything if a variant's scene is invalid.
   */
  std::vector<ComparisonRow>
  compare_scene(const std::string              &file,
                const std::vector<std::string> &overrides,
                const std::vector<std::string> &extra_variants,
                MPI_Comm                        communicator);
} // namespace vbe
