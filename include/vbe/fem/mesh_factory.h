#pragma once

#include <vbe/fem/curved_coarse_cells.h>
#include <vbe/fem/discretization_settings.h>

#include <deal.II/base/mpi.h>
#include <deal.II/grid/tria.h>

namespace vbe
{
  /**
   * @brief Fills the serial @p triangulation with the scene's coarse mesh
   * (unrefined; all hypercubes or all simplices) and checks that every
   * boundary id the settings name exists and every cell's material id is
   * one the scene defines. A geometry File (.geo, .step, ...) is meshed
   * by gmsh on rank 0 of @p comm and sent to the others (collective).
   * A second-order gmsh mesh fills @p curved (if given) with its cells'
   * curved maps. Throws InputError.
   */
  template <int dim>
  void
  create_coarse_mesh(const DiscretizationSettings &settings,
                     dealii::Triangulation<dim>   &triangulation,
                     MPI_Comm                      comm   = MPI_COMM_SELF,
                     CurvedCoarseCells<dim>       *curved = nullptr);
} // namespace vbe
