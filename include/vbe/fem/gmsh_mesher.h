#pragma once

#include <vbe/fem/curved_coarse_cells.h>
#include <vbe/fem/discretization_settings.h>
#include <vbe/fem/mesh_parameters.h>

#include <deal.II/base/mpi.h>
#include <deal.II/grid/tria.h>

#include <stdexcept>
#include <string>

namespace vbe
{
  /** gmsh could not mesh a geometry; what() is gmsh's reason, one line. */
  class GmshFailure : public std::runtime_error
  {
  public:
    using std::runtime_error::runtime_error;
  };

  /**
   * @brief Meshes the geometry @p file (.geo, .step, ...) in @p dimension
   * with the gmsh API and the options of @p meshing, as the gmsh command
   * line would (`gmsh -2|-3 -format msh22 ...`), and returns the .msh 2.2
   * text.
   *
   * gmsh runs in a child process of this one: its output goes nowhere,
   * and a crash inside gmsh (gmsh 4.8 segfaults on some inputs) becomes a
   * GmshFailure instead of ending vbe. Not collective.
   * Throws GmshFailure.
   */
  std::string
  mesh_geometry(const std::string                 &file,
                unsigned int                       dimension,
                const MeshParameters::GmshMeshing &meshing);

  /**
   * @brief Collective over @p comm: rank 0 meshes settings.mesh.file
   * (mesh_geometry) and every rank returns the same .msh text, or every
   * rank throws the same InputError naming the scene file, Mesh/File and
   * gmsh's reason.
   */
  std::string
  mesh_geometry_on_one_rank(const DiscretizationSettings &settings,
                            MPI_Comm                      comm);

  /**
   * @brief Collective: fills the serial @p triangulation on every rank
   * with the mesh gmsh makes of settings.mesh.file on rank 0. A mesh that
   * mixes cell kinds, or that is not all quadrilaterals/hexahedra when
   * Mesh recombine asks for them, is an InputError saying how many cells
   * are of the other kind.
   */
  template <int dim>
  void
  read_geometry(const DiscretizationSettings &settings,
                MPI_Comm                      comm,
                dealii::Triangulation<dim>   &triangulation,
                CurvedCoarseCells<dim>       *curved);
} // namespace vbe
