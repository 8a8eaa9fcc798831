#pragma once

#include <vbe/experiment/variant_runs.h>
#include <vbe/experiment/scene.h>

#include <mpi.h>

#include <string>
#include <vector>

namespace vbe
{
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
