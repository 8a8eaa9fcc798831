#pragma once

#include <deal.II/base/mpi.h>
#include <deal.II/base/point.h>
#include <deal.II/fe/mapping.h>
#include <deal.II/grid/tria.h>

#include <array>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace vbe
{
  /**
   * @brief The curved geometry of a second-order gmsh mesh: for each coarse
   * (level-0) cell, the positions of the support points of FE_Q(degree)
   * on it (in FE_Q's order), i.e. the cell's map from the unit cell.
   * Refined cells inherit the map of their coarse cell, so refinement
   * keeps the geometry gmsh made (it does not approach the CAD shape:
   * mesh finer in gmsh for that).
   */
  template <int dim>
  struct CurvedCoarseCells
  {
    unsigned int                                 degree = 0; // 0: none
    bool                                         simplex = false;
    std::vector<std::vector<dealii::Point<dim>>> support_points;
    /** Simplices, after curve_refined_simplices: the curved midpoint of
     * each edge of the refined cells, by its two (moved) end points. */
    std::map<std::array<double, 2 * dim>, dealii::Point<dim>> edge_midpoints;
  };

  /**
   * Reads a gmsh mesh (the text of a .msh file) into the serial @p
   * triangulation. Elements of order 2 in format 2.2 (quad9, hex27 and
   * their faces) become their corner cells, and their nodes go into @p
   * curved (if given); second-order triangles/tetrahedra and incomplete
   * (serendipity) elements are refused. Throws std::exception with the
   * reason.
   */
  template <int dim>
  void
  read_msh_text(const std::string          &text,
                dealii::Triangulation<dim> &triangulation,
                CurvedCoarseCells<dim>     *curved);

  /**
   * The mapping of a refined mesh of @p curved's coarse cells: MappingQ
   * of @p degree (<= curved.degree; 1: MappingQ1) whose support points are each coarse cell's map at
   * the refined cells' points (computed once); the vertices of the
   * refined cells are moved onto that map too, so that everything that
   * reads vertices (bounding boxes, point search) sees the curved body.
   * Call once, right after refinement, while the cells are still the
   * straight children of their coarse cells.
   */
  template <int dim>
  std::unique_ptr<const dealii::Mapping<dim>>
  make_curved_mapping(dealii::Triangulation<dim>   &triangulation,
                      const CurvedCoarseCells<dim> &curved,
                      unsigned int                  degree);

  /**
   * Serial, for a second-order simplex mesh refined in place: moves the
   * vertices of the refined cells onto their coarse cells' maps and
   * records every edge's curved midpoint in curved.edge_midpoints (what
   * the cells carry through flattening into the fully distributed mesh,
   * which forgets their coarse cells). Call right after refinement.
   */
  template <int dim>
  void
  curve_refined_simplices(dealii::Triangulation<dim> &triangulation,
                          CurvedCoarseCells<dim>     &curved);

  /**
   * The curved mapping of a (distributed) simplex mesh made from the cells
   * curve_refined_simplices curved: a MappingFEField of FE_SimplexP(2)
   * positions, the vertices' and the recorded edge midpoints'.
   */
  template <int dim>
  std::unique_ptr<const dealii::Mapping<dim>>
  make_curved_simplex_mapping(const dealii::Triangulation<dim> &triangulation,
                              const CurvedCoarseCells<dim>     &curved,
                              MPI_Comm                          comm);
} // namespace vbe
