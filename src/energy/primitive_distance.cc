#include <vbe/energy/primitive_distance.h>

#include <deal.II/base/exceptions.h>

#include <array>

namespace vbe
{
  namespace
  {
    using dealii::Tensor;

    /**
     * Below this sin^2 of the angle between two edges (or two sides of a
     * triangle) the line-line (point-plane) case is skipped: its formula
     * divides by |u x v|^2. The endpoint cases used instead are then within
     * sin^2 |u|^2 = 1e-16 |u|^2 of the true value, the round-off of the
     * coordinates squared.
     */
    constexpr double parallel_sin2 = 1e-16;

    /**
     * One case of a pair: q(lambda) = sum_k c_k(lambda) x_k, the vector
     * between the closest points of two features' affine hulls, affine in
     * the hulls' parameters lambda and taken at its minimum lambda*(x). The
     * squared distance is F = |q|^2 at lambda*, and by the envelope theorem
     *   dF/dx_k     = 2 c_k q,
     *   d2F/dx_k dx_l = 2 c_k c_l I - F_{x_k lambda} F_{lambda lambda}^{-1}
     *                   F_{lambda x_l},
     * with F_{x_k lambda_a} = 2 (slope_ka q + c_k g_a) and F_{lambda
     * lambda} = 2 G (g_a = dq/dlambda_a, G their Gram matrix). One
     * derivative routine then serves every case.
     */
    template <int dim, int n_vertices, int n_parameters> struct ClosestPoints
    {
      std::array<unsigned int, n_vertices> vertex; // index within the pair
      std::array<double, n_vertices>       weight; // c_k at lambda*
      std::array<std::array<double, n_parameters>, n_vertices>
          slope; // dc_k / dlambda_a, constant
      std::array<Tensor<1, dim>, n_parameters> direction; // g_a
      std::array<std::array<double, n_parameters>, n_parameters>
                     inverse_gram; // G^{-1}
      Tensor<1, dim> difference;   // q at lambda*
    };

    template <int dim>
    ClosestPoints<dim, 2, 0>
    point_point(const Tensor<1, dim> &a,
                const Tensor<1, dim> &b,
                const unsigned int    index_a,
                const unsigned int    index_b)
    {
      ClosestPoints<dim, 2, 0> c;
      c.vertex     = {{index_a, index_b}};
      c.weight     = {{1.0, -1.0}};
      c.difference = a - b;
      return c;
    }

    // q = p - (e0 + s (e1 - e0)).
    template <int dim>
    ClosestPoints<dim, 3, 1>
    point_line(const Tensor<1, dim>              &p,
               const Tensor<1, dim>              &e0,
               const Tensor<1, dim>              &e1,
               const std::array<unsigned int, 3> &indices)
    {
      const Tensor<1, dim> e      = e1 - e0;
      const Tensor<1, dim> r      = p - e0;
      const double         length = e * e;
      Assert(length > 0, dealii::ExcMessage("point-line: a zero-length edge"));
      const double             s = (r * e) / length;
      ClosestPoints<dim, 3, 1> c;
      c.vertex       = indices;
      c.weight       = {{1.0, s - 1.0, -s}};
      c.slope        = {{{{0.0}}, {{1.0}}, {{-1.0}}}};
      c.direction    = {{-e}};
      c.inverse_gram = {{{{1.0 / length}}}};
      c.difference   = r - s * e;
      return c;
    }

    // G^{-1} of two directions, with det G = |g0 x g1|^2 (no cancellation).
    std::array<std::array<double, 2>, 2>
    inverse_gram_3d(const Tensor<1, 3> &g0, const Tensor<1, 3> &g1)
    {
      const double det = dealii::cross_product_3d(g0, g1).norm_square();
      const double off = -(g0 * g1) / det;
      return {{{{(g1 * g1) / det, off}}, {{off, (g0 * g0) / det}}}};
    }

    // q = p - (t0 + b1 (t1 - t0) + b2 (t2 - t0)).
    ClosestPoints<3, 4, 2>
    point_plane(const Tensor<1, 3> &p,
                const Tensor<1, 3> &t0,
                const Tensor<1, 3> &t1,
                const Tensor<1, 3> &t2)
    {
      const Tensor<1, 3> u     = t1 - t0;
      const Tensor<1, 3> v     = t2 - t0;
      const Tensor<1, 3> r     = p - t0;
      const Tensor<1, 3> n     = dealii::cross_product_3d(u, v);
      const double       area2 = n * n;
      Assert(area2 > 0, dealii::ExcMessage("point-plane: a flat triangle"));
      // r = b1 u + b2 v + h n: cross products isolate b1 and b2.
      const double           b1 = dealii::cross_product_3d(r, v) * n / area2;
      const double           b2 = dealii::cross_product_3d(u, r) * n / area2;
      ClosestPoints<3, 4, 2> c;
      c.vertex = {{0, 1, 2, 3}};
      c.weight = {{1.0, b1 + b2 - 1.0, -b1, -b2}};
      c.slope  = {{{{0.0, 0.0}}, {{1.0, 1.0}}, {{-1.0, 0.0}}, {{0.0, -1.0}}}};
      c.direction    = {{-u, -v}};
      c.inverse_gram = inverse_gram_3d(u, v);
      // The residual at the computed (b1, b2), not h n: its square is off
      // by the square of their error only (F is stationary in lambda).
      c.difference = r - b1 * u - b2 * v;
      return c;
    }

    // q = (ea0 + s (ea1 - ea0)) - (eb0 + t (eb1 - eb0)).
    ClosestPoints<3, 4, 2>
    line_line(const Tensor<1, 3> &ea0,
              const Tensor<1, 3> &ea1,
              const Tensor<1, 3> &eb0,
              const Tensor<1, 3> &eb1)
    {
      const Tensor<1, 3> u  = ea1 - ea0;
      const Tensor<1, 3> v  = eb1 - eb0;
      const Tensor<1, 3> w  = ea0 - eb0;
      const Tensor<1, 3> n  = dealii::cross_product_3d(u, v);
      const double       n2 = n * n;
      Assert(n2 > 0, dealii::ExcMessage("line-line: parallel edges"));
      // w = -s u + t v + (a multiple of n).
      const double           s = dealii::cross_product_3d(v, w) * n / n2;
      const double           t = dealii::cross_product_3d(u, w) * n / n2;
      ClosestPoints<3, 4, 2> c;
      c.vertex = {{0, 1, 2, 3}};
      c.weight = {{1.0 - s, s, t - 1.0, -t}};
      c.slope  = {{{{-1.0, 0.0}}, {{1.0, 0.0}}, {{0.0, 1.0}}, {{0.0, -1.0}}}};
      c.direction    = {{u, -v}};
      c.inverse_gram = inverse_gram_3d(u, -v);
      c.difference   = w + s * u - t * v;
      return c;
    }

    // Writes |q|^2, its gradient and Hessian into the pair's coordinates
    // (the entries of vertices outside the case stay zero).
    template <int dim, int n_vertices, int n_parameters, int n>
    void
    evaluate(const ClosestPoints<dim, n_vertices, n_parameters> &c,
             double                                             &value,
             Tensor<1, n>                                       &gradient,
             Tensor<2, n>                                       &hessian)
    {
      const Tensor<1, dim> &q = c.difference;
      value                   = q * q;
      // m_ka = F_{x_k lambda_a} / 2 and G^{-1} m_k.
      std::array<std::array<Tensor<1, dim>, n_parameters>, n_vertices> m, gm;
      for (unsigned int k = 0; k < n_vertices; ++k)
        {
          for (unsigned int a = 0; a < n_parameters; ++a)
            m[k][a] = c.slope[k][a] * q + c.weight[k] * c.direction[a];
          for (unsigned int a = 0; a < n_parameters; ++a)
            {
              gm[k][a] = Tensor<1, dim>();
              for (unsigned int b = 0; b < n_parameters; ++b)
                gm[k][a] += c.inverse_gram[a][b] * m[k][b];
            }
          for (unsigned int i = 0; i < dim; ++i)
            gradient[dim * c.vertex[k] + i] = 2.0 * c.weight[k] * q[i];
        }
      for (unsigned int k = 0; k < n_vertices; ++k)
        for (unsigned int l = k; l < n_vertices; ++l)
          {
            const unsigned int row = dim * c.vertex[k];
            const unsigned int col = dim * c.vertex[l];
            for (unsigned int i = 0; i < dim; ++i)
              for (unsigned int j = 0; j < dim; ++j)
                {
                  double h = i == j ? 2.0 * c.weight[k] * c.weight[l] : 0.0;
                  for (unsigned int a = 0; a < n_parameters; ++a)
                    h -= 2.0 * m[k][a][i] * gm[l][a][j];
                  hessian[row + i][col + j] = h;
                  hessian[col + j][row + i] = h;
                }
          }
    }

    template <int n, typename Case, typename ClosestPointsType>
    SquaredDistance<n, Case>
    with_derivatives(const ClosestPointsType &c, const Case closest)
    {
      SquaredDistance<n, Case> out;
      out.closest = closest;
      evaluate(c, out.value, out.gradient, out.hessian);
      return out;
    }

    using Triangle = std::array<const Tensor<1, 3> *, 3>;

    // The feature of triangle t nearest to p by distance: for flat
    // triangles (no face case, and not C1 there anyway) and as a last
    // resort when round-off fails every test of feature_outside().
    PointTriangleCase
    nearest_edge_feature(const Tensor<1, 3> &p, const Triangle &t)
    {
      using C = PointTriangleCase;
      // Per edge (t_e, t_e+1): its start, end and interior.
      const std::array<std::array<C, 3>, 3> features = {
          {{{C::vertex_0, C::vertex_1, C::edge_01}},
           {{C::vertex_1, C::vertex_2, C::edge_12}},
           {{C::vertex_2, C::vertex_0, C::edge_20}}}};
      double best_distance = 0.0;
      C      best          = C::vertex_0;
      for (unsigned int e = 0; e < 3; ++e)
        {
          const Tensor<1, 3> &a  = *t[e];
          const Tensor<1, 3> &b  = *t[(e + 1) % 3];
          const PointEdgeCase pe = point_edge_case<3>(p, a, b);
          const double        d  = point_edge_squared_distance<3>(p, a, b, pe);
          if (e == 0 || d < best_distance)
            {
              best_distance = d;
              best          = features[e][static_cast<unsigned int>(pe)];
            }
        }
      return best;
    }

    /**
     * The feature of triangle t nearest to p when p's projection on the
     * plane is outside (w: its barycentric coordinates times |n|^2, one
     * negative): the edge with p on its outer side and within its strip,
     * else the vertex with p in its wedge (p - t_k at an obtuse angle to
     * both sides). These are sign tests, first order in x, so the switches
     * sit where they are to round-off; comparing the edges' distances,
     * which differ at second order there, would misplace them by
     * sqrt(eps) L and break C1 at that scale.
     */
    PointTriangleCase
    feature_outside(const Tensor<1, 3>          &p,
                    const Triangle              &t,
                    const std::array<double, 3> &w)
    {
      using C                       = PointTriangleCase;
      const std::array<C, 3> edge   = {{C::edge_01, C::edge_12, C::edge_20}};
      const std::array<C, 3> corner = {{C::vertex_0, C::vertex_1, C::vertex_2}};
      for (unsigned int e = 0; e < 3; ++e)
        if (w[(e + 2) % 3] < 0 &&
            point_edge_case<3>(p, *t[e], *t[(e + 1) % 3]) ==
                PointEdgeCase::edge)
          return edge[e];
      for (unsigned int k = 0; k < 3; ++k)
        {
          const Tensor<1, 3> &c = *t[k];
          if ((p - c) * (*t[(k + 1) % 3] - c) <= 0 &&
              (p - c) * (*t[(k + 2) % 3] - c) <= 0)
            return corner[k];
        }
      return nearest_edge_feature(p, t);
    }

    // An endpoint p (of the edge p p_other) and the closest point of the
    // edge (e0, e1) to it: a candidate closest pair of two edges.
    struct Candidate
    {
      double       squared_distance;
      EdgeEdgeCase closest;
      bool         mutual; // p is also the closest point of its edge
    };

    // Two convex sets' closest pair is a pair of mutually closest points:
    // testing that (signs, first order in x) rather than comparing the
    // candidates' distances places the switches to round-off, as in
    // feature_outside().
    Candidate
    endpoint_to_edge(const Tensor<1, 3>                &p,
                     const Tensor<1, 3>                &p_other,
                     const Tensor<1, 3>                &e0,
                     const Tensor<1, 3>                &e1,
                     const std::array<EdgeEdgeCase, 3> &cases)
    {
      const PointEdgeCase pe = point_edge_case<3>(p, e0, e1);
      const Tensor<1, 3>  e  = e1 - e0;
      const Tensor<1, 3>  y  = pe == PointEdgeCase::vertex_0 ? e0
                               : pe == PointEdgeCase::vertex_1
                                   ? e1
                                   : e0 + ((p - e0) * e / (e * e)) * e;
      return {(p - y).norm_square(),
              cases[static_cast<unsigned int>(pe)],
              (y - p) * (p_other - p) <= 0};
    }

    // Each case's closest points handed to f: the one dispatch of the
    // derivatives and of the weights.
    template <int dim, typename F>
    auto
    visit_point_edge(const Tensor<1, dim> &p,
                     const Tensor<1, dim> &e0,
                     const Tensor<1, dim> &e1,
                     const PointEdgeCase   closest,
                     F                   &&f)
    {
      switch (closest)
        {
        case PointEdgeCase::vertex_0:
          return f(point_point<dim>(p, e0, 0, 1));
        case PointEdgeCase::vertex_1:
          return f(point_point<dim>(p, e1, 0, 2));
        default:
          return f(point_line<dim>(p, e0, e1, {{0, 1, 2}}));
        }
    }

    template <typename F>
    auto
    visit_point_triangle(const Tensor<1, 3>     &p,
                         const Tensor<1, 3>     &t0,
                         const Tensor<1, 3>     &t1,
                         const Tensor<1, 3>     &t2,
                         const PointTriangleCase closest,
                         F                     &&f)
    {
      using C = PointTriangleCase;
      switch (closest)
        {
        case C::vertex_0:
          return f(point_point<3>(p, t0, 0, 1));
        case C::vertex_1:
          return f(point_point<3>(p, t1, 0, 2));
        case C::vertex_2:
          return f(point_point<3>(p, t2, 0, 3));
        case C::edge_01:
          return f(point_line<3>(p, t0, t1, {{0, 1, 2}}));
        case C::edge_12:
          return f(point_line<3>(p, t1, t2, {{0, 2, 3}}));
        case C::edge_20:
          return f(point_line<3>(p, t2, t0, {{0, 3, 1}}));
        default:
          return f(point_plane(p, t0, t1, t2));
        }
    }

    template <typename F>
    auto
    visit_edge_edge(const Tensor<1, 3> &ea0,
                    const Tensor<1, 3> &ea1,
                    const Tensor<1, 3> &eb0,
                    const Tensor<1, 3> &eb1,
                    const EdgeEdgeCase  closest,
                    F                 &&f)
    {
      using C = EdgeEdgeCase;
      switch (closest)
        {
        case C::a0_b0:
          return f(point_point<3>(ea0, eb0, 0, 2));
        case C::a0_b1:
          return f(point_point<3>(ea0, eb1, 0, 3));
        case C::a1_b0:
          return f(point_point<3>(ea1, eb0, 1, 2));
        case C::a1_b1:
          return f(point_point<3>(ea1, eb1, 1, 3));
        case C::a0_edge_b:
          return f(point_line<3>(ea0, eb0, eb1, {{0, 2, 3}}));
        case C::a1_edge_b:
          return f(point_line<3>(ea1, eb0, eb1, {{1, 2, 3}}));
        case C::edge_a_b0:
          return f(point_line<3>(eb0, ea0, ea1, {{2, 0, 1}}));
        case C::edge_a_b1:
          return f(point_line<3>(eb1, ea0, ea1, {{3, 0, 1}}));
        default:
          return f(line_line(ea0, ea1, eb0, eb1));
        }
    }

    // The weights c_k of a case on all n vertices of the pair (zero for
    // the vertices outside it).
    template <int n, typename ClosestPointsType>
    std::array<double, n>
    weights_of(const ClosestPointsType &c)
    {
      std::array<double, n> w{};
      for (unsigned int k = 0; k < c.vertex.size(); ++k)
        w[c.vertex[k]] = c.weight[k];
      return w;
    }
  } // namespace

  template <int dim>
  PointEdgeCase
  point_edge_case(const Tensor<1, dim> &p,
                  const Tensor<1, dim> &e0,
                  const Tensor<1, dim> &e1)
  {
    // The projection's parameter times |e|^2: no division, and a
    // zero-length edge is a vertex.
    const Tensor<1, dim> e     = e1 - e0;
    const double         along = (p - e0) * e;
    if (along <= 0)
      return PointEdgeCase::vertex_0;
    if (along >= e * e)
      return PointEdgeCase::vertex_1;
    return PointEdgeCase::edge;
  }

  template <int dim>
  double
  point_edge_squared_distance(const Tensor<1, dim> &p,
                              const Tensor<1, dim> &e0,
                              const Tensor<1, dim> &e1,
                              const PointEdgeCase   closest)
  {
    switch (closest)
      {
      case PointEdgeCase::vertex_0:
        return (p - e0).norm_square();
      case PointEdgeCase::vertex_1:
        return (p - e1).norm_square();
      default:
        return point_line<dim>(p, e0, e1, {{0, 1, 2}}).difference.norm_square();
      }
  }

  template <int dim>
  double
  point_edge_squared_distance(const Tensor<1, dim> &p,
                              const Tensor<1, dim> &e0,
                              const Tensor<1, dim> &e1)
  {
    return point_edge_squared_distance<dim>(
        p, e0, e1, point_edge_case<dim>(p, e0, e1));
  }

  template <int dim>
  PointEdgeDistance<dim>
  point_edge_distance(const Tensor<1, dim> &p,
                      const Tensor<1, dim> &e0,
                      const Tensor<1, dim> &e1,
                      const PointEdgeCase   closest)
  {
    return visit_point_edge<dim>(p, e0, e1, closest, [&](const auto &c) {
      return with_derivatives<3 * dim>(c, closest);
    });
  }

  template <int dim>
  PointEdgeDistance<dim>
  point_edge_distance(const Tensor<1, dim> &p,
                      const Tensor<1, dim> &e0,
                      const Tensor<1, dim> &e1)
  {
    return point_edge_distance<dim>(p, e0, e1, point_edge_case<dim>(p, e0, e1));
  }

  PointTriangleCase
  point_triangle_case(const Tensor<1, 3> &p,
                      const Tensor<1, 3> &t0,
                      const Tensor<1, 3> &t1,
                      const Tensor<1, 3> &t2)
  {
    const Tensor<1, 3> u = t1 - t0;
    const Tensor<1, 3> v = t2 - t0;
    const Tensor<1, 3> n = dealii::cross_product_3d(u, v);
    const Triangle     t = {{&t0, &t1, &t2}};
    if (!(n * n > parallel_sin2 * (u * u) * (v * v)))
      return nearest_edge_feature(p, t); // flat: no face
    // The barycentric coordinates of p's projection on the plane, times
    // |n|^2: signed areas of the sub-triangles (the offset along n drops
    // out of each).
    const std::array<double, 3> w = {
        {dealii::cross_product_3d(t1 - p, t2 - p) * n,
         dealii::cross_product_3d(t2 - p, t0 - p) * n,
         dealii::cross_product_3d(t0 - p, t1 - p) * n}};
    if (w[0] >= 0 && w[1] >= 0 && w[2] >= 0)
      return PointTriangleCase::face;
    return feature_outside(p, t, w);
  }

  PointTriangleDistance
  point_triangle_distance(const Tensor<1, 3>     &p,
                          const Tensor<1, 3>     &t0,
                          const Tensor<1, 3>     &t1,
                          const Tensor<1, 3>     &t2,
                          const PointTriangleCase closest)
  {
    return visit_point_triangle(p, t0, t1, t2, closest, [&](const auto &c) {
      return with_derivatives<12>(c, closest);
    });
  }

  PointTriangleDistance
  point_triangle_distance(const Tensor<1, 3> &p,
                          const Tensor<1, 3> &t0,
                          const Tensor<1, 3> &t1,
                          const Tensor<1, 3> &t2)
  {
    return point_triangle_distance(
        p, t0, t1, t2, point_triangle_case(p, t0, t1, t2));
  }

  double
  point_triangle_squared_distance(const Tensor<1, 3>     &p,
                                  const Tensor<1, 3>     &t0,
                                  const Tensor<1, 3>     &t1,
                                  const Tensor<1, 3>     &t2,
                                  const PointTriangleCase closest)
  {
    return visit_point_triangle(p, t0, t1, t2, closest, [](const auto &c) {
      return c.difference.norm_square();
    });
  }

  double
  point_triangle_squared_distance(const Tensor<1, 3> &p,
                                  const Tensor<1, 3> &t0,
                                  const Tensor<1, 3> &t1,
                                  const Tensor<1, 3> &t2)
  {
    return point_triangle_squared_distance(
        p, t0, t1, t2, point_triangle_case(p, t0, t1, t2));
  }

  EdgeEdgeCase
  edge_edge_case(const Tensor<1, 3> &ea0,
                 const Tensor<1, 3> &ea1,
                 const Tensor<1, 3> &eb0,
                 const Tensor<1, 3> &eb1)
  {
    const Tensor<1, 3> u  = ea1 - ea0;
    const Tensor<1, 3> v  = eb1 - eb0;
    const Tensor<1, 3> n  = dealii::cross_product_3d(u, v);
    const double       n2 = n * n;
    if (n2 > parallel_sin2 * (u * u) * (v * v))
      {
        // The lines' closest points' parameters s, t, times |n|^2.
        const Tensor<1, 3> w = ea0 - eb0;
        const double       s = dealii::cross_product_3d(v, w) * n;
        const double       t = dealii::cross_product_3d(u, w) * n;
        if (s >= 0 && s <= n2 && t >= 0 && t <= n2)
          return EdgeEdgeCase::edge_a_edge_b;
      }
    // Otherwise an endpoint is in the closest pair: the first of the four
    // endpoint-to-edge pairs that is mutually closest (the nearest if
    // round-off leaves none).
    using C                                   = EdgeEdgeCase;
    const std::array<Candidate, 4> candidates = {
        {endpoint_to_edge(
             ea0, ea1, eb0, eb1, {{C::a0_b0, C::a0_b1, C::a0_edge_b}}),
         endpoint_to_edge(
             ea1, ea0, eb0, eb1, {{C::a1_b0, C::a1_b1, C::a1_edge_b}}),
         endpoint_to_edge(
             eb0, eb1, ea0, ea1, {{C::a0_b0, C::a1_b0, C::edge_a_b0}}),
         endpoint_to_edge(
             eb1, eb0, ea0, ea1, {{C::a0_b1, C::a1_b1, C::edge_a_b1}})}};
    for (const Candidate &c : candidates)
      if (c.mutual)
        return c.closest;
    Candidate best = candidates[0];
    for (const Candidate &c : candidates)
      if (c.squared_distance < best.squared_distance)
        best = c;
    return best.closest;
  }

  EdgeEdgeDistance
  edge_edge_distance(const Tensor<1, 3> &ea0,
                     const Tensor<1, 3> &ea1,
                     const Tensor<1, 3> &eb0,
                     const Tensor<1, 3> &eb1,
                     const EdgeEdgeCase  closest)
  {
    return visit_edge_edge(ea0, ea1, eb0, eb1, closest, [&](const auto &c) {
      return with_derivatives<12>(c, closest);
    });
  }

  EdgeEdgeDistance
  edge_edge_distance(const Tensor<1, 3> &ea0,
                     const Tensor<1, 3> &ea1,
                     const Tensor<1, 3> &eb0,
                     const Tensor<1, 3> &eb1)
  {
    return edge_edge_distance(
        ea0, ea1, eb0, eb1, edge_edge_case(ea0, ea1, eb0, eb1));
  }

  double
  edge_edge_squared_distance(const Tensor<1, 3> &ea0,
                             const Tensor<1, 3> &ea1,
                             const Tensor<1, 3> &eb0,
                             const Tensor<1, 3> &eb1,
                             const EdgeEdgeCase  closest)
  {
    return visit_edge_edge(ea0, ea1, eb0, eb1, closest, [](const auto &c) {
      return c.difference.norm_square();
    });
  }

  double
  edge_edge_squared_distance(const Tensor<1, 3> &ea0,
                             const Tensor<1, 3> &ea1,
                             const Tensor<1, 3> &eb0,
                             const Tensor<1, 3> &eb1)
  {
    return edge_edge_squared_distance(
        ea0, ea1, eb0, eb1, edge_edge_case(ea0, ea1, eb0, eb1));
  }

  template <int dim>
  std::array<double, 3>
  point_edge_weights(const Tensor<1, dim> &p,
                     const Tensor<1, dim> &e0,
                     const Tensor<1, dim> &e1,
                     const PointEdgeCase   closest)
  {
    return visit_point_edge<dim>(p, e0, e1, closest, [](const auto &c) {
      return weights_of<3>(c);
    });
  }

  std::array<double, 4>
  point_triangle_weights(const Tensor<1, 3>     &p,
                         const Tensor<1, 3>     &t0,
                         const Tensor<1, 3>     &t1,
                         const Tensor<1, 3>     &t2,
                         const PointTriangleCase closest)
  {
    return visit_point_triangle(p, t0, t1, t2, closest, [](const auto &c) {
      return weights_of<4>(c);
    });
  }

  std::array<double, 4>
  edge_edge_weights(const Tensor<1, 3> &ea0,
                    const Tensor<1, 3> &ea1,
                    const Tensor<1, 3> &eb0,
                    const Tensor<1, 3> &eb1,
                    const EdgeEdgeCase  closest)
  {
    return visit_edge_edge(ea0, ea1, eb0, eb1, closest, [](const auto &c) {
      return weights_of<4>(c);
    });
  }

  double
  edge_edge_mollifier_threshold(const Tensor<1, 3> &ea0_rest,
                                const Tensor<1, 3> &ea1_rest,
                                const Tensor<1, 3> &eb0_rest,
                                const Tensor<1, 3> &eb1_rest)
  {
    return 1e-3 * (ea0_rest - ea1_rest).norm_square() *
           (eb0_rest - eb1_rest).norm_square();
  }

  EdgeEdgeMollifier
  edge_edge_mollifier(const Tensor<1, 3> &ea0,
                      const Tensor<1, 3> &ea1,
                      const Tensor<1, 3> &eb0,
                      const Tensor<1, 3> &eb1,
                      const double        threshold)
  {
    EdgeEdgeMollifier  out;
    const Tensor<1, 3> u = ea1 - ea0;
    const Tensor<1, 3> v = eb1 - eb0;
    const Tensor<1, 3> n = dealii::cross_product_3d(u, v);
    const double       c = n * n;
    if (!(c < threshold)) // also a zero threshold (a zero-length rest edge)
      return out;
    const double x   = c / threshold;
    const double dm  = 2.0 * (1.0 - x) / threshold; // m'(c)
    const double ddm = -2.0 / (threshold * threshold);
    out.value        = (2.0 - x) * x;
    // c = |u x v|^2: dc/du = 2 v x n, dc/dv = 2 n x u, and its Hessian in
    // (u, v) from d(u x v) = du x v + u x dv.
    const std::array<Tensor<1, 3>, 2> dc = {
        {2.0 * dealii::cross_product_3d(v, n),
         2.0 * dealii::cross_product_3d(n, u)}};
    std::array<std::array<Tensor<2, 3>, 2>, 2> ddc;
    Tensor<2, 3>                               identity;
    for (unsigned int i = 0; i < 3; ++i)
      identity[i][i] = 1.0;
    ddc[0][0] = 2.0 * ((v * v) * identity - dealii::outer_product(v, v));
    ddc[1][1] = 2.0 * ((u * u) * identity - dealii::outer_product(u, u));
    Tensor<2, 3> n_cross; // n_cross w = n x w
    n_cross[0][1] = -n[2];
    n_cross[0][2] = n[1];
    n_cross[1][0] = n[2];
    n_cross[1][2] = -n[0];
    n_cross[2][0] = -n[1];
    n_cross[2][1] = n[0];
    ddc[0][1]     = 2.0 * (dealii::outer_product(u, v) - (u * v) * identity) -
                2.0 * n_cross;
    ddc[1][0] = dealii::transpose(ddc[0][1]);
    // Vertex k moves edge k / 2 (u or v) with sign -1 (start) or +1 (end).
    for (unsigned int k = 0; k < 4; ++k)
      {
        const double sk = k % 2 == 0 ? -1.0 : 1.0;
        for (unsigned int i = 0; i < 3; ++i)
          out.gradient[3 * k + i] = dm * sk * dc[k / 2][i];
        for (unsigned int l = 0; l < 4; ++l)
          {
            const double sl = l % 2 == 0 ? -1.0 : 1.0;
            for (unsigned int i = 0; i < 3; ++i)
              for (unsigned int j = 0; j < 3; ++j)
                out.hessian[3 * k + i][3 * l + j] =
                    sk * sl *
                    (dm * ddc[k / 2][l / 2][i][j] +
                     ddm * dc[k / 2][i] * dc[l / 2][j]);
          }
      }
    return out;
  }

  template PointEdgeCase
  point_edge_case<2>(const Tensor<1, 2> &,
                     const Tensor<1, 2> &,
                     const Tensor<1, 2> &);
  template PointEdgeCase
  point_edge_case<3>(const Tensor<1, 3> &,
                     const Tensor<1, 3> &,
                     const Tensor<1, 3> &);
  template double
  point_edge_squared_distance<2>(const Tensor<1, 2> &,
                                 const Tensor<1, 2> &,
                                 const Tensor<1, 2> &,
                                 PointEdgeCase);
  template double
  point_edge_squared_distance<3>(const Tensor<1, 3> &,
                                 const Tensor<1, 3> &,
                                 const Tensor<1, 3> &,
                                 PointEdgeCase);
  template double
  point_edge_squared_distance<2>(const Tensor<1, 2> &,
                                 const Tensor<1, 2> &,
                                 const Tensor<1, 2> &);
  template double
  point_edge_squared_distance<3>(const Tensor<1, 3> &,
                                 const Tensor<1, 3> &,
                                 const Tensor<1, 3> &);
  template PointEdgeDistance<2>
  point_edge_distance<2>(const Tensor<1, 2> &,
                         const Tensor<1, 2> &,
                         const Tensor<1, 2> &,
                         PointEdgeCase);
  template PointEdgeDistance<3>
  point_edge_distance<3>(const Tensor<1, 3> &,
                         const Tensor<1, 3> &,
                         const Tensor<1, 3> &,
                         PointEdgeCase);
  template PointEdgeDistance<2>
  point_edge_distance<2>(const Tensor<1, 2> &,
                         const Tensor<1, 2> &,
                         const Tensor<1, 2> &);
  template PointEdgeDistance<3>
  point_edge_distance<3>(const Tensor<1, 3> &,
                         const Tensor<1, 3> &,
                         const Tensor<1, 3> &);
  template std::array<double, 3>
  point_edge_weights<2>(const Tensor<1, 2> &,
                        const Tensor<1, 2> &,
                        const Tensor<1, 2> &,
                        PointEdgeCase);
  template std::array<double, 3>
  point_edge_weights<3>(const Tensor<1, 3> &,
                        const Tensor<1, 3> &,
                        const Tensor<1, 3> &,
                        PointEdgeCase);
} // namespace vbe
