#pragma once

#include <vbe/fem/discretization_settings.h>

#include <mpi.h>

namespace vbe
{
  /** What a scene's discretization will take, estimated before it exists. */
  struct MemoryEstimate
  {
    double cells = 0; // after the global refinements
    double dofs  = 0;
    double bytes = 0; // per rank: mesh, dofs, matrices, solver, vectors
  };

  /**
   * @brief Estimates the memory of @p settings from its coarse mesh, before
   * refining: cells x 2^(dim r), dofs and matrix couplings from the
   * element, the measured bytes per dof of vbe's runs (doc/scale.md,
   * doc/performance.md: 6.4 kB per Q1 dof, 8.5 kB per Q2 dof, a per-rank
   * base of the libraries) and, for a direct solver, its fill (c n^(4/3)
   * entries, c measured for MUMPS with METIS and for KLU), and with
   * contact between surfaces the surface every rank holds: 4^r times
   * @p coarse_boundary_faces faces (3D; 2D: 2^r), their triangles'
   * vertices at 3 kB each (positions, candidates, the active pairs' 12 x 12
   * Hessian blocks, 4.2 kB per vertex in the fully pressed slabs of
   * bench/contact/surface_contact_cost.cc; a scene rarely presses more
   * than half its surface). Good to a factor of about 2: enough
   * to refuse a mesh that is orders of magnitude too large before building
   * it.
   */
  MemoryEstimate
  estimate_memory(const DiscretizationSettings &settings,
                  double       coarse_cells,
                  double       coarse_boundary_faces,
                  bool         simplex,
                  unsigned int n_ranks);

  /**
   * The bytes each rank may use: Discretization / Memory limit (GiB) if
   * set, else MemAvailable of /proc/meminfo divided by the ranks on this
   * node; the smallest over all ranks, so that every rank reaches the same
   * verdict. Collective.
   */
  double
  memory_limit_bytes(const DiscretizationSettings &settings, MPI_Comm comm);
} // namespace vbe
