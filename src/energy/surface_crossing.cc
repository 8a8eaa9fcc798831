#include <vbe/energy/contact_candidates.h>
#include <vbe/energy/surface_crossing.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace vbe
{
  namespace
  {
    double
    orient(const dealii::Point<3> &a, const dealii::Point<3> &b,
           const dealii::Point<3> &c, const dealii::Point<3> &d)
    {
      return dealii::cross_product_3d(b - a, c - a) * (d - a);
    }

    double
    orient(const dealii::Point<2> &a, const dealii::Point<2> &b,
           const dealii::Point<2> &c)
    {
      const auto u = b - a, v = c - a;
      return u[0] * v[1] - u[1] * v[0];
    }

    // Whether segments pq and ab meet (touching counts); collinear ones
    // where their extents along the line overlap.
    bool
    crosses(const dealii::Point<2> &p, const dealii::Point<2> &q,
            const dealii::Point<2> &a, const dealii::Point<2> &b)
    {
      const double s1 = orient(a, b, p), s2 = orient(a, b, q);
      const double s3 = orient(p, q, a), s4 = orient(p, q, b);
      if (s1 == 0 && s2 == 0)
        {
          const auto   axis = q - p;
          const double t0 = (a - p) * axis, t1 = (b - p) * axis;
          return std::max(t0, t1) >= 0 && std::min(t0, t1) <= axis * axis;
        }
      return !((s1 > 0 && s2 > 0) || (s1 < 0 && s2 < 0)) &&
             !((s3 > 0 && s4 > 0) || (s3 < 0 && s4 < 0));
    }

    // Drops the coordinate along which @p normal is largest.
    dealii::Point<2>
    in_plane(const dealii::Point<3> &x, const dealii::Tensor<1, 3> &normal)
    {
      unsigned int drop = 0;
      for (unsigned int d = 1; d < 3; ++d)
        if (std::abs(normal[d]) > std::abs(normal[drop]))
          drop = d;
      return dealii::Point<2>(x[(drop + 1) % 3], x[(drop + 2) % 3]);
    }

    bool
    inside(const dealii::Point<2> &p, const dealii::Point<2> &a,
           const dealii::Point<2> &b, const dealii::Point<2> &c)
    {
      const double u = orient(a, b, p), v = orient(b, c, p), w = orient(c, a, p);
      return (u >= 0 && v >= 0 && w >= 0) || (u <= 0 && v <= 0 && w <= 0);
    }

    // Segment pq against triangle abc: the ends on opposite sides (or
    // on it) and the line through the triangle's three edges alike; a
    // segment in the triangle's plane is tested in that plane.
    bool
    crosses(const dealii::Point<3> &p, const dealii::Point<3> &q,
            const dealii::Point<3> &a, const dealii::Point<3> &b,
            const dealii::Point<3> &c)
    {
      const double sp = orient(a, b, c, p), sq = orient(a, b, c, q);
      if ((sp > 0 && sq > 0) || (sp < 0 && sq < 0))
        return false;
      if (sp == 0 && sq == 0)
        {
          const auto n = dealii::cross_product_3d(b - a, c - a);
          const auto P = in_plane(p, n), Q = in_plane(q, n), A = in_plane(a, n),
                     B = in_plane(b, n), C = in_plane(c, n);
          return inside(P, A, B, C) || inside(Q, A, B, C) ||
                 crosses(P, Q, A, B) || crosses(P, Q, B, C) ||
                 crosses(P, Q, C, A);
        }
      const double u = orient(p, q, a, b), v = orient(p, q, b, c),
                   w = orient(p, q, c, a);
      return (u >= 0 && v >= 0 && w >= 0) || (u <= 0 && v <= 0 && w <= 0);
    }
  } // namespace

  template <int dim>
  std::optional<std::string>
  find_surface_crossing(const ContactSurface<dim>             &surface,
                        const std::vector<dealii::Point<dim>> &x,
                        const bool                             self_contact)
  {
    double longest = 0.0;
    std::vector<std::vector<unsigned int>> edges_at(surface.vertices.size());
    for (unsigned int e = 0; e < surface.edges.size(); ++e)
      {
        const auto &[a, b] = surface.edges[e];
        longest            = std::max(longest, x[a].distance(x[b]));
        edges_at[a].push_back(e);
        edges_at[b].push_back(e);
      }
    const auto candidates =
      find_contact_candidates(surface, x, x, longest, self_contact);
    for (const auto &[vertex, face] : candidates.vertex_face)
      for (const auto e : edges_at[vertex])
        {
          const auto &f = surface.faces[face];
          const auto &[p, q] = surface.edges[e];
          if (std::count(f.begin(), f.end(), p) + std::count(f.begin(), f.end(), q) > 0)
            continue; // neighbours: they share a vertex
          bool hit = false;
          if constexpr (dim == 3)
            hit = crosses(x[p], x[q], x[f[0]], x[f[1]], x[f[2]]);
          else
            hit = crosses(x[p], x[q], x[f[0]], x[f[1]]);
          if (!hit)
            continue;
          std::ostringstream where;
          where << "the surface edge from (" << x[p] << ") to (" << x[q]
                << ") passes through the face at (" << x[f[0]] << ")";
          return where.str();
        }
    return std::nullopt;
  }

  template std::optional<std::string>
  find_surface_crossing(const ContactSurface<2> &,
                        const std::vector<dealii::Point<2>> &, bool);
  template std::optional<std::string>
  find_surface_crossing(const ContactSurface<3> &,
                        const std::vector<dealii::Point<3>> &, bool);
} // namespace vbe
