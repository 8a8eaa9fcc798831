#pragma once

#include <vbe/fem/contact_surface.h>

#include <deal.II/base/point.h>

#include <string>
#include <vector>

namespace vbe
{
  /**
   * Writes the contact surface at positions @p x as VTK XML polydata
   * (.vtp): its triangles (2D: segments) exactly as the contact term sees
   * them, with the body of each vertex
   * (ContactSurface::body, the numbers of body_forces.csv). ParaView
   * shows what touches; the scene tests hand the file to CGAL, an
   * intersection test independent of vbe's distance code. Call on one
   * rank; throws std::runtime_error if the file cannot be written.
   */
  template <int dim>
  void
  write_contact_surface(const ContactSurface<dim>             &surface,
                        const std::vector<dealii::Point<dim>> &x,
                        const std::string                     &filename);
} // namespace vbe
