#pragma once

// The independent oracle of issue 24 for "never an intersection": CGAL's
// Polygon Mesh Processing decides whether the triangles of a deformed
// contact surface intersect, with exact predicates, without any of vbe's
// distance or collision code. Triangles that share a vertex or an edge
// intersect only if they overlap beyond what they share (CGAL's rule).

#include <vbe/fem/contact_surface.h>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>

#include <vector>

namespace vbe_test
{
  /** Whether the surface's triangles at positions @p x (per surface vertex)
   * intersect one another, within a body or between bodies. The triangles
   * are oriented consistently by CGAL first (vbe's are not); a surface
   * that cannot be (not a manifold) is reported as intersecting. */
  inline bool
  surface_self_intersects(const vbe::ContactSurface<3>        &surface,
                          const std::vector<dealii::Point<3>> &x)
  {
    namespace PMP = CGAL::Polygon_mesh_processing;
    using Kernel  = CGAL::Exact_predicates_inexact_constructions_kernel;
    using Mesh    = CGAL::Surface_mesh<Kernel::Point_3>;
    std::vector<Kernel::Point_3>          points;
    std::vector<std::vector<std::size_t>> triangles;
    for (const auto &p : x)
      points.emplace_back(p[0], p[1], p[2]);
    for (const auto &f : surface.faces)
      triangles.push_back({f[0], f[1], f[2]});
    const std::size_t n_points = points.size();
    PMP::orient_polygon_soup(points, triangles);
    if (points.size() != n_points)
      return true; // vertices duplicated: not a manifold surface
    Mesh mesh;
    PMP::polygon_soup_to_polygon_mesh(points, triangles, mesh);
    return PMP::does_self_intersect(mesh);
  }
} // namespace vbe_test
