// Squared distances between surface primitives (issue 24): point-edge (2D
// and 3D), point-triangle and edge-edge against a brute-force minimization
// over the primitives' parameters, and at configurations that break naive
// formulas (on an edge's line, above a vertex, parallel, collinear, shared
// and zero-length edges, flat triangles). Derivatives, continuity across
// case boundaries and the mollifier: test_primitive_distance_derivatives.cc.

#include <vbe/energy/primitive_distance.h>

#include "primitive_pairs.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <iostream>
#include <limits>
#include <map>
#include <random>
#include <tuple>
#include <utility>
#include <vector>

namespace
{
  using namespace vbe;
  using namespace vbe_test;

  // ------------------------------------------------------------ the oracle

  /**
   * The minimum of f(s, t) over the parameters in the domain (t = 0 for
   * one parameter): the best point of a dense grid, then a pattern search
   * (the 25 neighbours at spacing h, or 5 with one parameter; h doubles
   * after a move and halves after none) until h < resolution. f is a convex
   * quadratic on a convex domain, so no local minimum traps it.
   */
  template <typename Function, typename Inside>
  double
  brute_force_minimum(const Function &f,
                      const Inside   &inside,
                      const int       n_parameters,
                      const double    resolution)
  {
    const int n_grid = n_parameters == 1 ? 2000 : 100;
    double    best   = std::numeric_limits<double>::infinity();
    double    s = 0, t = 0;
    for (int i = 0; i <= n_grid; ++i)
      for (int j = 0; j <= (n_parameters == 1 ? 0 : n_grid); ++j)
        if (inside(double(i) / n_grid, double(j) / n_grid) &&
            f(double(i) / n_grid, double(j) / n_grid) < best)
          {
            best = f(double(i) / n_grid, double(j) / n_grid);
            s    = double(i) / n_grid;
            t    = double(j) / n_grid;
          }
    const int reach = n_parameters == 1 ? 0 : 2;
    for (double h = 1.0 / n_grid; h >= resolution;)
      {
        bool         moved = false;
        const double s0 = s, t0 = t;
        for (int i = -2; i <= 2; ++i)
          for (int j = -reach; j <= reach; ++j)
            {
              const double sc = s0 + i * h, tc = t0 + j * h;
              if (inside(sc, tc) && f(sc, tc) < best)
                {
                  best  = f(sc, tc);
                  s     = sc;
                  t     = tc;
                  moved = true;
                }
            }
        h = moved ? std::min(2 * h, 1.0 / n_grid) : h / 2;
      }
    return best;
  }

  constexpr double oracle_resolution = 1e-12;

  /**
   * How far above the true minimum the oracle may stop: it ends within
   * r = 100 resolution of the minimizer on these well-shaped
   * configurations, so F (quadratic in the parameters, F = |q|^2 with q
   * affine, dq/dlambda_a = g_a) is over-estimated by at most
   * |dF/dlambda| r + |d2F/dlambda2| r^2 / 2 <= 2 |q| sum|g_a| r +
   * (sum|g_a|)^2 r^2; plus the round-off of squared coordinates.
   */
  double
  oracle_tolerance(const double value, const double sum_g, const double size)
  {
    const double r = 100 * oracle_resolution;
    return 2 * std::sqrt(value) * sum_g * r + sum_g * sum_g * r * r +
           64 * eps * size * size;
  }

  template <int dim>
  double
  oracle_point_edge(const Tensor<1, dim> &p,
                    const Tensor<1, dim> &e0,
                    const Tensor<1, dim> &e1)
  {
    return brute_force_minimum(
        [&](double s, double) {
          return (p - (1 - s) * e0 - s * e1).norm_square();
        },
        [](double s, double) { return s >= 0 && s <= 1; },
        1,
        oracle_resolution);
  }

  double
  oracle_point_triangle(const Vec3 &p,
                        const Vec3 &t0,
                        const Vec3 &t1,
                        const Vec3 &t2)
  {
    return brute_force_minimum(
        [&](double s, double t) {
          return (p - (1 - s - t) * t0 - s * t1 - t * t2).norm_square();
        },
        [](double s, double t) { return s >= 0 && t >= 0 && s + t <= 1; },
        2,
        oracle_resolution);
  }

  double
  oracle_edge_edge(const Vec3 &a0,
                   const Vec3 &a1,
                   const Vec3 &b0,
                   const Vec3 &b1)
  {
    return brute_force_minimum(
        [&](double s, double t) {
          return ((1 - s) * a0 + s * a1 - (1 - t) * b0 - t * b1).norm_square();
        },
        [](double s, double t) { return s >= 0 && s <= 1 && t >= 0 && t <= 1; },
        2,
        oracle_resolution);
  }

  // --------------------------------------------------- values vs oracle

  TEST(PrimitiveDistance, PointEdgeMatchesBruteForce)
  {
    std::mt19937 rng(1);
    double       gap = 0;
    for (unsigned int i = 0; i < 300; ++i)
      {
        const auto   x2 = random_point_edge<2>(rng, 1.0);
        const auto   x3 = random_point_edge<3>(rng, 1.0);
        const double d2 = point_edge_squared_distance<2>(
            vertex<2>(x2, 0), vertex<2>(x2, 1), vertex<2>(x2, 2));
        const double d3 = point_edge_squared_distance<3>(
            vertex<3>(x3, 0), vertex<3>(x3, 1), vertex<3>(x3, 2));
        const double o2 = oracle_point_edge<2>(
            vertex<2>(x2, 0), vertex<2>(x2, 1), vertex<2>(x2, 2));
        const double o3 = oracle_point_edge<3>(
            vertex<3>(x3, 0), vertex<3>(x3, 1), vertex<3>(x3, 2));
        const double g2 = (vertex<2>(x2, 2) - vertex<2>(x2, 1)).norm();
        const double g3 = (vertex<3>(x3, 2) - vertex<3>(x3, 1)).norm();
        // The oracle never goes below the minimum (it samples the edge).
        EXPECT_LE(d2, o2 + 64 * eps * 16) << i;
        EXPECT_LE(o2 - d2, oracle_tolerance(o2, g2, 4.0)) << i;
        EXPECT_LE(d3, o3 + 64 * eps * 16) << i;
        EXPECT_LE(o3 - d3, oracle_tolerance(o3, g3, 4.0)) << i;
        const auto full = point_edge_distance<2>(
            vertex<2>(x2, 0), vertex<2>(x2, 1), vertex<2>(x2, 2));
        EXPECT_EQ(full.value, d2);
        gap = std::max({gap, std::abs(o2 - d2), std::abs(o3 - d3)});
      }
    std::cout << "point-edge: largest |oracle - d| " << gap << '\n';
  }

  TEST(PrimitiveDistance, PointTriangleMatchesBruteForce)
  {
    std::mt19937                     rng(2);
    std::map<PointTriangleCase, int> hits;
    double                           gap = 0;
    for (unsigned int i = 0; i < 300; ++i)
      {
        const std::array<Vec3, 3> t = random_triangle(rng, 0.01);
        const Vec3                p = point_near(rng, t);
        const double d = point_triangle_squared_distance(p, t[0], t[1], t[2]);
        const double o = oracle_point_triangle(p, t[0], t[1], t[2]);
        const double g = (t[1] - t[0]).norm() + (t[2] - t[0]).norm();
        EXPECT_LE(d, o + 64 * eps * 36) << i;
        EXPECT_LE(o - d, oracle_tolerance(o, g, 6.0)) << i;
        const auto full = point_triangle_distance(p, t[0], t[1], t[2]);
        EXPECT_EQ(full.value, d);
        ++hits[full.closest];
        gap = std::max(gap, std::abs(o - d));
      }
    EXPECT_EQ(hits.size(), 7u) << "not every case was compared";
    std::cout << "point-triangle: largest |oracle - d| " << gap << '\n';
  }

  TEST(PrimitiveDistance, EdgeEdgeMatchesBruteForce)
  {
    std::mt19937                rng(3);
    std::map<EdgeEdgeCase, int> hits;
    double                      gap = 0;
    for (unsigned int i = 0; i < 400; ++i)
      {
        const auto   x  = random_edge_edge(rng, 1.0, 0.01);
        const Vec3   a0 = vertex<3>(x, 0), a1 = vertex<3>(x, 1);
        const Vec3   b0 = vertex<3>(x, 2), b1 = vertex<3>(x, 3);
        const double d = edge_edge_squared_distance(a0, a1, b0, b1);
        const double o = oracle_edge_edge(a0, a1, b0, b1);
        const double g = (a1 - a0).norm() + (b1 - b0).norm();
        EXPECT_LE(d, o + 64 * eps * 36) << i;
        EXPECT_LE(o - d, oracle_tolerance(o, g, 6.0)) << i;
        const auto full = edge_edge_distance(a0, a1, b0, b1);
        EXPECT_EQ(full.value, d);
        ++hits[full.closest];
        gap = std::max(gap, std::abs(o - d));
      }
    EXPECT_EQ(hits.size(), 9u) << "not every case was compared";
    std::cout << "edge-edge: largest |oracle - d| " << gap << '\n';
  }

  // ------------------------------------------------ hard configurations

  /**
   * The classified distance at x against its expected value, finite, and
   * continuous there: at x +- 1e-9 L along random directions the value
   * moves by at most |g| 1e-9 L and the gradient by |H| 1e-9 L (plus
   * round-off), whatever case each side falls in; the gradient only if
   * @p c1 (not at flat triangles, where the closest point's weights on
   * the vertices jump).
   */
  template <typename Pair>
  void
  check_hard(const Tensor<1, Pair::n> &x,
             const double              expected,
             const char               *what,
             const bool                c1 = true)
  {
    constexpr int n = Pair::n;
    const auto    d = Pair::evaluate(x, Pair::classify(x));
    const double  L = size_of<Pair::space, n>(x);
    ASSERT_TRUE(all_finite(d.value, d.gradient, d.hessian)) << what;
    EXPECT_NEAR(d.value, expected, 64 * eps * L * L) << what;
    std::mt19937 rng(5);
    for (unsigned int i = 0; i < 40; ++i)
      {
        Tensor<1, n> direction = random_vector<n>(rng, -1, 1);
        direction *= 1e-9 * L / direction.norm();
        for (const double sign : {-1.0, 1.0})
          {
            const Tensor<1, n> y = x + sign * direction;
            const auto         e = Pair::evaluate(y, Pair::classify(y));
            ASSERT_TRUE(all_finite(e.value, e.gradient, e.hessian)) << what;
            const double H = std::max(d.hessian.norm(), e.hessian.norm());
            EXPECT_LE(std::abs(e.value - d.value),
                      d.gradient.norm() * 1e-9 * L + H * 1e-18 * L * L +
                          64 * eps * L * L)
                << what;
            if (c1)
              {
                EXPECT_LE((e.gradient - d.gradient).norm(),
                          H * 1e-9 * L + 64 * eps * L)
                    << what;
              }
          }
      }
  }

  TEST(PrimitiveDistance, PointOnAnEdgesLine)
  {
    using C       = PointTriangleCase;
    const Vec3 t0 = vec(0, 0, 0), t1 = vec(1, 0, 0), t2 = vec(0, 1, 0);
    const std::array<std::tuple<Vec3, C, double>, 7> points = {
        {{vec(2, 0, 0), C::vertex_1, 1.0},
         {vec(-0.5, 0, 0), C::vertex_0, 0.25},
         {vec(0, 3, 0), C::vertex_2, 4.0},
         {vec(1.5, -0.5, 0), C::vertex_1, 0.5}, // on edge 12's line
         {vec(2, 0, 0.5), C::vertex_1, 1.25},   // above the extension
         {vec(-1, 2, 0), C::vertex_2, 2.0},     // on edge 12's line, past t2
         {vec(0.5, -0.1, 0.7), C::edge_01, 0.5}}};
    for (const auto &[p, c, d] : points)
      {
        EXPECT_EQ(point_triangle_case(p, t0, t1, t2), c) << p;
        check_hard<PointTrianglePair>(four(p, t0, t1, t2), d, "point-triangle");
      }
    // Above an edge (face and edge_01 meet), on it, inside the face.
    check_hard<PointTrianglePair>(
        four(vec(0.5, 0, 0.7), t0, t1, t2), 0.49, "above edge");
    check_hard<PointTrianglePair>(
        four(vec(0.5, 0, 0), t0, t1, t2), 0.0, "on edge");
    check_hard<PointTrianglePair>(
        four(vec(0.2, 0.3, 0), t0, t1, t2), 0.0, "in face");
    // 2D point-edge and edge-edge with a point on the other's line.
    Tensor<1, 2> p2, e0, e1;
    e1[0] = 1;
    p2[0] = 2;
    EXPECT_EQ(point_edge_case<2>(p2, e0, e1), PointEdgeCase::vertex_1);
    check_hard<PointEdgePair<2>>(
        pack<2, 3>({{p2, e0, e1}}), 1.0, "2D, past e1");
    p2[0] = 0.5;
    check_hard<PointEdgePair<2>>(
        pack<2, 3>({{p2, e0, e1}}), 0.0, "2D, on edge");
    const auto x = four(t0, t1, vec(2, 0, 0), vec(2, 1, 1));
    EXPECT_EQ(EdgeEdgePair::classify(x), EdgeEdgeCase::a1_b0);
    check_hard<EdgeEdgePair>(x, 1.0, "edge-edge, eb0 on ea's line");
  }

  TEST(PrimitiveDistance, PointAboveAVertex)
  {
    std::mt19937 rng(31);
    for (unsigned int i = 0; i < 20; ++i)
      {
        const std::array<Vec3, 3> t = random_triangle(rng, 0.05);
        const Vec3 n = dealii::cross_product_3d(t[1] - t[0], t[2] - t[0]);
        for (unsigned int k = 0; k < 3; ++k)
          for (const double side : {-0.7, 0.7})
            {
              const Vec3 p = t[k] + side * n / n.norm();
              check_hard<PointTrianglePair>(
                  four(p, t[0], t[1], t[2]), 0.49, "above a vertex");
            }
      }
  }

  TEST(PrimitiveDistance, ParallelEdges)
  {
    using E       = EdgeEdgeCase;
    const Vec3 a0 = vec(0, 0, 0), a1 = vec(1, 0, 0);
    // Exactly parallel, overlapping (both orientations) and apart.
    for (const auto &[b0, b1, d] : std::vector<std::tuple<Vec3, Vec3, double>>{
             {vec(0.5, 1, 0), vec(1.5, 1, 0), 1.0},
             {vec(1.5, 1, 0), vec(0.5, 1, 0), 1.0},
             {vec(-0.5, 0, 1), vec(2, 0, 1), 1.0}, // b covers a
             {vec(2, 1, 0), vec(3, 1, 0), 2.0}})
      {
        const auto x = four(a0, a1, b0, b1);
        EXPECT_NE(EdgeEdgePair::classify(x), E::edge_a_edge_b);
        const auto e = EdgeEdgePair::evaluate(x, EdgeEdgePair::classify(x));
        ASSERT_TRUE(all_finite(e.value, e.gradient, e.hessian));
        EXPECT_NEAR(e.value, d, 64 * eps);
        EXPECT_NEAR(e.value, oracle_edge_edge(a0, a1, b0, b1), 1e-12);
      }
    // Parallel to 1e-10 (the endpoint cases) and 1e-6 (line-line allowed):
    // the brute-force minimum.
    for (const double tilt : {1e-10, -1e-10, 1e-6, -1e-6})
      for (const double shift : {0.5, -0.3, 0.9})
        {
          const Vec3 b0 = vec(shift, 1, 0), b1 = vec(shift + 1, 1, tilt);
          const auto x = four(a0, a1, b0, b1);
          const auto e = EdgeEdgePair::evaluate(x, EdgeEdgePair::classify(x));
          ASSERT_TRUE(all_finite(e.value, e.gradient, e.hessian)) << tilt;
          EXPECT_NEAR(e.value, oracle_edge_edge(a0, a1, b0, b1), 1e-12)
              << tilt << ' ' << shift;
          if (std::abs(tilt) < 1e-8)
            {
              EXPECT_NE(e.closest, E::edge_a_edge_b);
            }
        }
    // The same under a rotation and translation: the distance is invariant.
    const double c = std::cos(0.7), s = std::sin(0.7);
    const auto   move = [&](const Vec3 &v) {
      return vec(c * v[0] - s * v[1] + 3, s * v[0] + c * v[1] - 2, v[2] + 5);
    };
    const Vec3 b0 = vec(0.5, 1, 0), b1 = vec(1.5, 1, 0);
    EXPECT_NEAR(
        edge_edge_squared_distance(move(a0), move(a1), move(b0), move(b1)),
        1.0,
        1e-14);
  }

  TEST(PrimitiveDistance, CollinearAndSharedEndpointEdges)
  {
    const Vec3 a0 = vec(0, 0, 0), a1 = vec(1, 0, 0);
    for (const auto &[b0, b1, d, what] :
         std::vector<std::tuple<Vec3, Vec3, double, const char *>>{
             {vec(2, 0, 0), vec(3, 0, 0), 1.0, "collinear, apart"},
             {vec(3, 0, 0), vec(2, 0, 0), 1.0, "collinear, reversed"},
             {vec(0.5, 0, 0), vec(1.5, 0, 0), 0.0, "collinear, overlapping"},
             {vec(1, 0, 0), vec(2, 0, 0), 0.0, "continuing a"},
             {vec(0, 0, 0), vec(0, 1, 0), 0.0, "sharing a0"},
             {vec(1, 1, 1), vec(1, 0, 0), 0.0, "sharing a1"},
             {vec(0, 0, 0), vec(-1, 0, 0), 0.0, "sharing a0, opposite"}})
      {
        const auto x = four(a0, a1, b0, b1);
        const auto e = EdgeEdgePair::evaluate(x, EdgeEdgePair::classify(x));
        ASSERT_TRUE(all_finite(e.value, e.gradient, e.hessian)) << what;
        EXPECT_NEAR(e.value, d, 64 * eps) << what;
        EXPECT_NEAR(e.value, oracle_edge_edge(a0, a1, b0, b1), 1e-12) << what;
      }
  }

  TEST(PrimitiveDistance, ZeroLengthEdgesAndFlatTriangles)
  {
    const Vec3 p = vec(0.3, 0.2, 1), b0 = vec(-1, 0, 0), b1 = vec(1, 0.5, 0);
    // A zero-length edge is a point.
    auto e = edge_edge_distance(p, p, b0, b1);
    ASSERT_TRUE(all_finite(e.value, e.gradient, e.hessian));
    EXPECT_DOUBLE_EQ(e.value, point_edge_squared_distance<3>(p, b0, b1));
    e = edge_edge_distance(b0, b1, p, p);
    ASSERT_TRUE(all_finite(e.value, e.gradient, e.hessian));
    EXPECT_DOUBLE_EQ(e.value, point_edge_squared_distance<3>(p, b0, b1));
    e = edge_edge_distance(p, p, b0, b0);
    EXPECT_EQ(e.closest, EdgeEdgeCase::a0_b0);
    EXPECT_DOUBLE_EQ(e.value, (p - b0).norm_square());
    Tensor<1, 2> q, f;
    q[1]          = 2;
    const auto pe = point_edge_distance<2>(q, f, f);
    ASSERT_TRUE(all_finite(pe.value, pe.gradient, pe.hessian));
    EXPECT_EQ(pe.value, 4.0);
    // Flat triangles: collinear, to 1e-12, and collapsed to a point.
    const Vec3 t0 = vec(0, 0, 0), t1 = vec(1, 0, 0), t2 = vec(2, 0, 0);
    for (const auto &[r, d] : std::vector<std::pair<Vec3, double>>{
             {vec(1.5, 1, 0), 1.0}, {vec(3, 0, 1), 2.0}, {vec(0.5, 0, 0), 0.0}})
      {
        const auto x = four(r, t0, t1, t2);
        EXPECT_NE(PointTrianglePair::classify(x), PointTriangleCase::face);
        check_hard<PointTrianglePair>(x, d, "collinear triangle", false);
        const Vec3 t2_tilted = vec(2, 1e-12, 0);
        const auto pt        = point_triangle_distance(r, t0, t1, t2_tilted);
        ASSERT_TRUE(all_finite(pt.value, pt.gradient, pt.hessian));
        EXPECT_NEAR(
            pt.value, oracle_point_triangle(r, t0, t1, t2_tilted), 1e-12);
        const auto dot = point_triangle_distance(r, t1, t1, t1);
        ASSERT_TRUE(all_finite(dot.value, dot.gradient, dot.hessian));
        EXPECT_EQ(dot.value, (r - t1).norm_square());
      }
  }
} // namespace
