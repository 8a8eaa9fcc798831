#pragma once

#include <vbe/fem/contact_surface.h>

#include <deal.II/base/point.h>

#include <optional>
#include <string>
#include <vector>

namespace vbe
{
  /**
   * An edge of the contact surface at @p x that passes through or touches
   * a face it shares no vertex with (3D: a segment through a triangle; 2D:
   * two segments that cross), between different connected surfaces, or
   * any two with @p self_contact: a description of the first one found,
   * or nothing. The check of a scene's initial state, whose barrier is
   * undefined where surfaces cross: distances alone do not see a
   * crossing, since crossing primitives can keep all their vertices away.
   * Uses the broad phase with the longest edge as its reach, so that an
   * edge through a face has a vertex among the face's candidates.
   */
  template <int dim>
  std::optional<std::string>
  find_surface_crossing(const ContactSurface<dim>             &surface,
                        const std::vector<dealii::Point<dim>> &x,
                        bool                                   self_contact);
} // namespace vbe
