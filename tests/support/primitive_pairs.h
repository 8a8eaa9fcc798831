#pragma once

// Configurations of surface primitives for the tests of
// energy/primitive_distance.h: packed coordinate vectors (dim entries per
// vertex, in the argument order of the distance functions), seeded random
// well-shaped configurations that reach every case, and per pair its
// classification and fixed-case evaluation on a packed vector.

#include <vbe/energy/primitive_distance.h>

#include <deal.II/base/tensor.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>

namespace vbe_test
{
  using dealii::Tensor;
  using Vec3 = Tensor<1, 3>;

  constexpr double eps = std::numeric_limits<double>::epsilon();

  inline Vec3
  vec(const double x, const double y, const double z)
  {
    Vec3 v;
    v[0] = x;
    v[1] = y;
    v[2] = z;
    return v;
  }

  template <int dim>
  Tensor<1, dim>
  random_vector(std::mt19937 &rng, const double lo, const double hi)
  {
    std::uniform_real_distribution<double> uniform(lo, hi);
    Tensor<1, dim>                         v;
    for (unsigned int i = 0; i < dim; ++i)
      v[i] = uniform(rng);
    return v;
  }

  inline double
  sin2(const Vec3 &a, const Vec3 &b)
  {
    return dealii::cross_product_3d(a, b).norm_square() /
           (a.norm_square() * b.norm_square());
  }

  // A configuration of n_vertices points as one vector, x[dim * k + i].
  template <int dim, int n>
  Tensor<1, dim>
  vertex(const Tensor<1, n> &x, const unsigned int k)
  {
    Tensor<1, dim> v;
    for (unsigned int i = 0; i < dim; ++i)
      v[i] = x[dim * k + i];
    return v;
  }

  template <int dim, int n_vertices>
  Tensor<1, dim * n_vertices>
  pack(const std::array<Tensor<1, dim>, n_vertices> &points)
  {
    Tensor<1, dim * n_vertices> x;
    for (unsigned int k = 0; k < n_vertices; ++k)
      for (unsigned int i = 0; i < dim; ++i)
        x[dim * k + i] = points[k][i];
    return x;
  }

  // The largest distance between two vertices: the configuration's size.
  template <int dim, int n>
  double
  size_of(const Tensor<1, n> &x)
  {
    double size2 = 0;
    for (unsigned int k = 0; k < n / dim; ++k)
      for (unsigned int l = 0; l < k; ++l)
        {
          double d2 = 0;
          for (unsigned int i = 0; i < dim; ++i)
            d2 += (x[dim * k + i] - x[dim * l + i]) *
                  (x[dim * k + i] - x[dim * l + i]);
          size2 = std::max(size2, d2);
        }
    return std::sqrt(size2);
  }

  template <int n>
  bool
  all_finite(const double        value,
             const Tensor<1, n> &gradient,
             const Tensor<2, n> &hessian)
  {
    bool finite = std::isfinite(value);
    for (unsigned int i = 0; i < n; ++i)
      {
        finite = finite && std::isfinite(gradient[i]);
        for (unsigned int j = 0; j < n; ++j)
          finite = finite && std::isfinite(hessian[i][j]);
      }
    return finite;
  }

  inline Tensor<1, 12>
  four(const Vec3 &a, const Vec3 &b, const Vec3 &c, const Vec3 &d)
  {
    return pack<3, 4>({{a, b, c, d}});
  }

  // ------------------------------------------------------ configurations

  // A triangle in [-1, 1]^3 whose angles all have sin^2 >= min_sin2.
  inline std::array<Vec3, 3>
  random_triangle(std::mt19937 &rng, const double min_sin2)
  {
    while (true)
      {
        const std::array<Vec3, 3> t = {{random_vector<3>(rng, -1, 1),
                                        random_vector<3>(rng, -1, 1),
                                        random_vector<3>(rng, -1, 1)}};
        if (sin2(t[1] - t[0], t[2] - t[0]) >= min_sin2 &&
            sin2(t[0] - t[1], t[2] - t[1]) >= min_sin2 &&
            sin2(t[0] - t[2], t[1] - t[2]) >= min_sin2)
          return t;
      }
  }

  // A point near the triangle: barycentric (1 - a - b, a, b) with a, b in
  // [-1, 2], offset along the normal, so that every region is hit.
  inline Vec3
  point_near(std::mt19937 &rng, const std::array<Vec3, 3> &t)
  {
    std::uniform_real_distribution<double> in_plane(-1, 2), off(-1, 1);
    const Vec3                             u = t[1] - t[0], v = t[2] - t[0];
    const Vec3                             n = dealii::cross_product_3d(u, v);
    return t[0] + in_plane(rng) * u + in_plane(rng) * v +
           off(rng) * n / n.norm();
  }

  // Point-triangle configurations (p, t0, t1, t2), scaled by 'scale'.
  inline Tensor<1, 12>
  random_point_triangle(std::mt19937 &rng, const double scale)
  {
    const std::array<Vec3, 3> t = random_triangle(rng, 0.05);
    const Vec3                p = point_near(rng, t);
    return scale * pack<3, 4>({{p, t[0], t[1], t[2]}});
  }

  // Edge pairs in [-1, 1]^3 with sin^2 of their angle >= min_sin2.
  inline Tensor<1, 12>
  random_edge_edge(std::mt19937 &rng, const double scale, const double min_sin2)
  {
    while (true)
      {
        const std::array<Vec3, 4> e = {{random_vector<3>(rng, -1, 1),
                                        random_vector<3>(rng, -1, 1),
                                        random_vector<3>(rng, -1, 1),
                                        random_vector<3>(rng, -1, 1)}};
        if (sin2(e[1] - e[0], e[3] - e[2]) >= min_sin2 &&
            (e[1] - e[0]).norm() > 0.2 && (e[3] - e[2]).norm() > 0.2)
          return scale * pack<3, 4>(e);
      }
  }

  template <int dim>
  Tensor<1, 3 * dim>
  random_point_edge(std::mt19937 &rng, const double scale)
  {
    while (true)
      {
        const Tensor<1, dim> e0 = random_vector<dim>(rng, -1, 1);
        const Tensor<1, dim> e1 = random_vector<dim>(rng, -1, 1);
        if ((e1 - e0).norm() < 0.3)
          continue;
        std::uniform_real_distribution<double> along(-1, 2);
        const Tensor<1, dim>                   p =
            e0 + along(rng) * (e1 - e0) + random_vector<dim>(rng, -0.7, 0.7);
        return scale * pack<dim, 3>({{p, e0, e1}});
      }
  }

  // The pairs' evaluations on packed configurations.
  template <int dim> struct PointEdgePair
  {
    static constexpr int space   = dim;
    static constexpr int n       = 3 * dim;
    static constexpr int n_cases = 3;
    using Case                   = vbe::PointEdgeCase;
    static Case
    classify(const Tensor<1, n> &x)
    {
      return vbe::point_edge_case<dim>(
          vertex<dim>(x, 0), vertex<dim>(x, 1), vertex<dim>(x, 2));
    }
    static vbe::PointEdgeDistance<dim>
    evaluate(const Tensor<1, n> &x, const Case c)
    {
      return vbe::point_edge_distance<dim>(
          vertex<dim>(x, 0), vertex<dim>(x, 1), vertex<dim>(x, 2), c);
    }
  };

  struct PointTrianglePair
  {
    static constexpr int space   = 3;
    static constexpr int n       = 12;
    static constexpr int n_cases = 7;
    using Case                   = vbe::PointTriangleCase;
    static Case
    classify(const Tensor<1, n> &x)
    {
      return vbe::point_triangle_case(
          vertex<3>(x, 0), vertex<3>(x, 1), vertex<3>(x, 2), vertex<3>(x, 3));
    }
    static vbe::PointTriangleDistance
    evaluate(const Tensor<1, n> &x, const Case c)
    {
      return vbe::point_triangle_distance(vertex<3>(x, 0),
                                          vertex<3>(x, 1),
                                          vertex<3>(x, 2),
                                          vertex<3>(x, 3),
                                          c);
    }
  };

  struct EdgeEdgePair
  {
    static constexpr int space   = 3;
    static constexpr int n       = 12;
    static constexpr int n_cases = 9;
    using Case                   = vbe::EdgeEdgeCase;
    static Case
    classify(const Tensor<1, n> &x)
    {
      return vbe::edge_edge_case(
          vertex<3>(x, 0), vertex<3>(x, 1), vertex<3>(x, 2), vertex<3>(x, 3));
    }
    static vbe::EdgeEdgeDistance
    evaluate(const Tensor<1, n> &x, const Case c)
    {
      return vbe::edge_edge_distance(vertex<3>(x, 0),
                                     vertex<3>(x, 1),
                                     vertex<3>(x, 2),
                                     vertex<3>(x, 3),
                                     c);
    }
  };
} // namespace vbe_test
