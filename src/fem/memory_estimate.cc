#include <vbe/fem/memory_estimate.h>

#include <deal.II/base/mpi.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

namespace vbe
{
  MemoryEstimate
  estimate_memory(const DiscretizationSettings &settings,
                  const double       coarse_cells,
                  const double       coarse_boundary_faces,
                  const bool         simplex,
                  const unsigned int n_ranks)
  {
    const unsigned int dim = settings.dimension;
    const double       p   = settings.discretization.fe_degree;
    MemoryEstimate     e;
    // Each refinement splits a cell into 2^dim (hypercubes and simplices).
    e.cells = coarse_cells *
              std::pow(2.0, double(dim * settings.mesh.global_refinements));
    // Nodes per cell and couplings per row, away from the boundary.
    double nodes_per_cell, couplings;
    if (!simplex)
      {
        nodes_per_cell = std::pow(p, dim);
        couplings      = std::pow(2 * p + 1, dim);
      }
    else if (dim == 3)
      {
        nodes_per_cell = p == 1 ? 1.0 / 5.5 : 1.4; // vertices, + edges
        couplings      = p == 1 ? 15 : 60;
      }
    else
      {
        nodes_per_cell = p == 1 ? 0.5 : 2.0;
        couplings      = p == 1 ? 7 : 19;
      }
    e.dofs = dim * e.cells * nodes_per_cell;
    const double row_entries = dim * couplings;
    // Fitted to the measured peaks: 6.4 kB/dof (Q1, 81 entries per row)
    // and 8.5 kB/dof (Q2, 375) at 526k dofs.
    double bytes = e.dofs * (5.8e3 + 7.1 * row_entries);
    // Where each row has at most 256 entries, the cells' matrix entries'
    // places in the matrix, a byte each (LocalAssemblyIndices::positions):
    // 0.19 kB/dof at Q1 hexahedra.
    const double cell_dofs =
      dim * (simplex ? (dim == 3 ? (p + 1) * (p + 2) * (p + 3) / 6 :
                                   (p + 1) * (p + 2) / 2) :
                       std::pow(p + 1, dim));
    if (row_entries <= 256)
      bytes += e.cells * cell_dofs * cell_dofs;
    // Matrix-free Newton holds no matrix of the Q_p pattern (no Hessian,
    // mass matrix or pattern): the tangent cache, vectors and the coarse
    // levels, measured 0.92 kB/dof at 4M Q2 dofs and 1.55 at 526k with the
    // base (two ranks, doc/matrix_free.md): 1.0 kB/dof above it.
    if (settings.linear_solver == "matrix_free")
      bytes = e.dofs * 1.0e3;
    // Fill of a direct factorization, c n^(4/3) entries of 12 bytes: c ~ 10
    // for MUMPS with METIS (919 MB at 70k Q1 dofs), ~ 100 for KLU's AMD
    // ordering (577 MB at 12k Q2 dofs); auto is direct below 1000 dofs.
    const std::string &solver = settings.linear_solver;
    const double       fill   = solver == "klu" ? 100.0 :
                                solver == "mumps" ? 10.0 :
                                (solver == "auto" && e.dofs < 1000) ? 100.0 :
                                                                       0.0;
    bytes += 12.0 * fill * std::pow(e.dofs, 4.0 / 3.0);
    e.bytes = 150e6 + bytes / n_ranks;
    if (settings.replicated_contact_surface)
      {
        // Surface vertices: a face's nodes, p^(dim-1) per quadrilateral
        // face (shared with the neighbours), about half that per triangle.
        const double faces =
          coarse_boundary_faces *
          std::pow(2.0, double((dim - 1) * settings.mesh.global_refinements));
        const double nodes = std::pow(p, dim - 1) * (simplex ? 0.5 : 1.0);
        e.bytes += 3e3 * faces * nodes;
      }
    return e;
  }

  namespace
  {
    double
    available_bytes()
    {
      std::ifstream meminfo("/proc/meminfo");
      std::string   line;
      while (std::getline(meminfo, line))
        if (line.rfind("MemAvailable:", 0) == 0)
          {
            std::istringstream in(line.substr(13));
            double             kilobytes = 0;
            in >> kilobytes;
            return kilobytes * 1024.0;
          }
      return std::numeric_limits<double>::infinity(); // not Linux: no guard
    }
  } // namespace

  double
  memory_limit_bytes(const DiscretizationSettings &settings, MPI_Comm comm)
  {
    double limit = settings.discretization.memory_limit_gib * 1073741824.0;
    if (limit <= 0)
      {
        unsigned int local_ranks = 1;
        for (const char *name : {"OMPI_COMM_WORLD_LOCAL_SIZE", "MPI_LOCALNRANKS"})
          if (const char *value = std::getenv(name))
            local_ranks = std::max(1, std::atoi(value));
        limit = available_bytes() / local_ranks;
      }
    return dealii::Utilities::MPI::min(limit, comm);
  }
} // namespace vbe
