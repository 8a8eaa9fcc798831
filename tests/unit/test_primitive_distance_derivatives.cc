// Derivatives of the squared distances between surface primitives (issue
// 24): the gradient and Hessian of every case by central differences,
// continuity and C1 across case boundaries, and IPC's edge-edge mollifier
// (one from its threshold on, C1 there, derivatives by differences).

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

  // -------------------------------------------- derivatives by differences

  /**
   * Central differences of the value (against the gradient) and of the
   * gradient (against the Hessian) of case c's formula, kept fixed so that
   * it is smooth across the region's boundary, with step h = 1e-6 L (L the
   * configuration's size). The error is truncation h^2 f''' / 6 plus
   * round-off eps |terms| / h; with terms ~ L^2, f''' ~ K / L and f'''' ~
   * K / L^2 (K a shape factor, ~10 on these well-shaped configurations):
   *   gradient: (eps 1e6 + 1e-12 K / 6) L ~ 2.4e-10 L,
   *   Hessian:  eps 1e6 (|g|_max + L) / L + 1e-12 K / 6 ~ 5e-10
   * (the gradient's round-off is eps times the coordinates, ~ L). The
   * checks allow 'safety' times these.
   */
  template <typename Pair>
  std::array<double, 2>
  finite_difference_errors(const Tensor<1, Pair::n> &x,
                           const typename Pair::Case c,
                           const double              h)
  {
    constexpr int n    = Pair::n;
    const auto    at_x = Pair::evaluate(x, c);
    double        e_g = 0, e_h = 0;
    for (unsigned int j = 0; j < n; ++j)
      {
        Tensor<1, n> plus = x, minus = x;
        plus[j] += h;
        minus[j] -= h;
        const double step = plus[j] - minus[j]; // the representable step
        const auto   fp   = Pair::evaluate(plus, c);
        const auto   fm   = Pair::evaluate(minus, c);
        e_g               = std::max(
            e_g, std::abs((fp.value - fm.value) / step - at_x.gradient[j]));
        for (unsigned int i = 0; i < n; ++i)
          e_h = std::max(e_h,
                         std::abs((fp.gradient[i] - fm.gradient[i]) / step -
                                  at_x.hessian[i][j]));
      }
    return {{e_g, e_h}};
  }

  template <int n>
  double
  max_abs(const Tensor<1, n> &v)
  {
    double m = 0;
    for (unsigned int i = 0; i < n; ++i)
      m = std::max(m, std::abs(v[i]));
    return m;
  }

  constexpr double shape_factor = 10; // K above
  constexpr double safety       = 30; // tolerance over the estimate

  /**
   * Configurations from 'generate' (sizes 1e-3 to 1e3) until every case has
   * 20, each checked by finite_difference_errors(); also the gradient sums
   * to zero over the vertices (translation invariance) and the Hessian is
   * symmetric. Prints the largest errors per case (gradient error / L,
   * Hessian error).
   */
  template <typename Pair, typename Generate>
  void
  check_derivatives_in_every_case(const Generate    &generate,
                                  const unsigned int seed,
                                  const char        *name)
  {
    constexpr int                           n = Pair::n, dim = Pair::space;
    std::mt19937                            rng(seed);
    std::uniform_real_distribution<double>  log_size(-3, 3);
    std::array<unsigned int, Pair::n_cases> hits{};
    std::array<std::array<double, 2>, Pair::n_cases> worst{};
    for (unsigned int attempt = 0;
         attempt < 100000 && *std::min_element(hits.begin(), hits.end()) < 20;
         ++attempt)
      {
        const Tensor<1, n> x = generate(rng, std::pow(10.0, log_size(rng)));
        const auto         c = Pair::classify(x);
        const unsigned int k = static_cast<unsigned int>(c);
        if (hits[k] >= 20)
          continue;
        ++hits[k];
        const double L    = size_of<dim, n>(x);
        const double h    = 1e-6 * L;
        const auto   at_x = Pair::evaluate(x, c);
        ASSERT_TRUE(all_finite(at_x.value, at_x.gradient, at_x.hessian));
        const auto   e = finite_difference_errors<Pair>(x, c, h);
        const double tol_g =
            safety * (eps * L * L / h + h * h * shape_factor / 6 / L);
        const double tol_h = safety * (eps * (max_abs(at_x.gradient) + L) / h +
                                       h * h * shape_factor / 6 / (L * L));
        EXPECT_LE(e[0], tol_g) << name << " case " << k << " L " << L;
        EXPECT_LE(e[1], tol_h) << name << " case " << k << " L " << L;
        worst[k][0] = std::max(worst[k][0], e[0] / L);
        worst[k][1] = std::max(worst[k][1], e[1]);
        Tensor<1, dim> sum;
        for (unsigned int v = 0; v < n / dim; ++v)
          sum += vertex<dim>(at_x.gradient, v);
        EXPECT_LE(sum.norm(), 64 * eps * L) << name << " case " << k;
        for (unsigned int i = 0; i < n; ++i)
          for (unsigned int j = 0; j < i; ++j)
            EXPECT_EQ(at_x.hessian[i][j], at_x.hessian[j][i]);
      }
    for (unsigned int k = 0; k < Pair::n_cases; ++k)
      {
        EXPECT_GE(hits[k], 20u) << name << " case " << k << " hit too rarely";
        std::cout << name << " case " << k << ": " << hits[k]
                  << " configurations, max |FD - gradient| / L = "
                  << worst[k][0] << ", max |FD - Hessian| = " << worst[k][1]
                  << '\n';
      }
  }

  TEST(PrimitiveDistance, PointEdgeDerivativesInEveryCase)
  {
    check_derivatives_in_every_case<PointEdgePair<2>>(
        random_point_edge<2>, 11, "point-edge 2D");
    check_derivatives_in_every_case<PointEdgePair<3>>(
        random_point_edge<3>, 12, "point-edge 3D");
  }

  TEST(PrimitiveDistance, PointTriangleDerivativesInEveryCase)
  {
    check_derivatives_in_every_case<PointTrianglePair>(
        random_point_triangle, 13, "point-triangle");
  }

  TEST(PrimitiveDistance, EdgeEdgeDerivativesInEveryCase)
  {
    check_derivatives_in_every_case<EdgeEdgePair>(
        [](std::mt19937 &rng, const double scale) {
          return random_edge_edge(rng, scale, 0.05);
        },
        14,
        "edge-edge");
  }

  // ----------------------------------------------- continuity at switches

  /**
   * Bisects the straight path from xa to xb (of different cases) down to
   * a step of 1e-9 L and checks the two configurations on either side of
   * the switch: values agree to |g| |dx| and gradients to |H| |dx| (C1),
   * plus round-off. Returns the two cases.
   */
  template <typename Pair>
  std::pair<unsigned int, unsigned int>
  check_across_switch(const Tensor<1, Pair::n> &xa,
                      const Tensor<1, Pair::n> &xb)
  {
    constexpr int n  = Pair::n;
    const auto    ca = Pair::classify(xa);
    double        lo = 0, hi = 1;
    const double  L = size_of<Pair::space, n>(xa);
    while ((hi - lo) * (xb - xa).norm() > 1e-9 * L)
      {
        const double mid = 0.5 * (lo + hi);
        (Pair::classify(xa + mid * (xb - xa)) == ca ? lo : hi) = mid;
      }
    const Tensor<1, n> x_lo = xa + lo * (xb - xa), x_hi = xa + hi * (xb - xa);
    const auto         d_lo = Pair::evaluate(x_lo, Pair::classify(x_lo));
    const auto         d_hi = Pair::evaluate(x_hi, Pair::classify(x_hi));
    const double       dx   = (x_hi - x_lo).norm();
    const double       g = std::max(d_lo.gradient.norm(), d_hi.gradient.norm());
    const double       H = std::max(d_lo.hessian.norm(), d_hi.hessian.norm());
    EXPECT_LE(std::abs(d_lo.value - d_hi.value), g * dx + 64 * eps * L * L);
    EXPECT_LE((d_lo.gradient - d_hi.gradient).norm(), H * dx + 64 * eps * L);
    return {static_cast<unsigned int>(d_lo.closest),
            static_cast<unsigned int>(d_hi.closest)};
  }

  TEST(PrimitiveDistance, ContinuousAndC1AcrossCaseBoundaries)
  {
    std::mt19937 rng(21);
    using T = PointTriangleCase;
    std::map<std::pair<T, T>, int> triangle_switches;
    for (unsigned int i = 0; i < 400; ++i)
      {
        const std::array<Vec3, 3> t = random_triangle(rng, 0.05);
        const auto xa = pack<3, 4>({{point_near(rng, t), t[0], t[1], t[2]}});
        const auto xb = pack<3, 4>({{point_near(rng, t), t[0], t[1], t[2]}});
        if (PointTrianglePair::classify(xa) == PointTrianglePair::classify(xb))
          continue;
        const auto s = check_across_switch<PointTrianglePair>(xa, xb);
        ++triangle_switches[std::minmax(T(s.first), T(s.second))];
      }
    for (const auto edge : {T::edge_01, T::edge_12, T::edge_20})
      EXPECT_GT((triangle_switches[{edge, T::face}]), 0);
    for (const auto &[vertex, edge] :
         std::vector<std::pair<T, T>>{{T::vertex_0, T::edge_01},
                                      {T::vertex_1, T::edge_01},
                                      {T::vertex_1, T::edge_12},
                                      {T::vertex_2, T::edge_12},
                                      {T::vertex_2, T::edge_20},
                                      {T::vertex_0, T::edge_20}})
      EXPECT_GT((triangle_switches[{vertex, edge}]), 0);

    using E = EdgeEdgeCase;
    std::map<std::pair<E, E>, int> edge_switches;
    for (unsigned int i = 0; i < 600; ++i)
      {
        const auto xa = random_edge_edge(rng, 1.0, 0.05);
        auto       xb = random_edge_edge(rng, 1.0, 0.05);
        for (unsigned int j = 0; j < 6; ++j) // edge a stays, edge b moves
          xb[j] = xa[j];
        if (sin2(vertex<3>(xb, 1) - vertex<3>(xb, 0),
                 vertex<3>(xb, 3) - vertex<3>(xb, 2)) < 0.05 ||
            EdgeEdgePair::classify(xa) == EdgeEdgePair::classify(xb))
          continue;
        const auto s = check_across_switch<EdgeEdgePair>(xa, xb);
        ++edge_switches[std::minmax(E(s.first), E(s.second))];
      }
    for (const auto line :
         {E::a0_edge_b, E::a1_edge_b, E::edge_a_b0, E::edge_a_b1})
      EXPECT_GT((edge_switches[std::minmax(line, E::edge_a_edge_b)]), 0);
    EXPECT_GT((edge_switches[{E::a0_b0, E::a0_edge_b}]), 0);
    EXPECT_GT((edge_switches[{E::a1_b1, E::edge_a_b1}]), 0);

    for (unsigned int i = 0; i < 200; ++i)
      {
        const auto xa = random_point_edge<2>(rng, 1.0);
        auto       xb = random_point_edge<2>(rng, 1.0);
        for (unsigned int j = 2; j < 6; ++j)
          xb[j] = xa[j];
        if (PointEdgePair<2>::classify(xa) != PointEdgePair<2>::classify(xb))
          check_across_switch<PointEdgePair<2>>(xa, xb);
      }
  }

  // ---------------------------------------------------------- mollifier

  TEST(EdgeEdgeMollifier, OneFromTheThresholdOn)
  {
    std::mt19937 rng(41);
    for (unsigned int i = 0; i < 100; ++i)
      {
        const auto   x  = random_edge_edge(rng, 1.0, 0.01);
        const Vec3   a0 = vertex<3>(x, 0), a1 = vertex<3>(x, 1);
        const Vec3   b0 = vertex<3>(x, 2), b1 = vertex<3>(x, 3);
        const double threshold = edge_edge_mollifier_threshold(a0, a1, b0, b1);
        EXPECT_NEAR(threshold,
                    1e-3 * (a1 - a0).norm_square() * (b1 - b0).norm_square(),
                    1e-18);
        // sin^2 >= 0.01 > 1e-3: above the threshold.
        const auto m = edge_edge_mollifier(a0, a1, b0, b1, threshold);
        EXPECT_EQ(m.value, 1.0);
        EXPECT_EQ(m.gradient.norm(), 0.0);
        EXPECT_EQ(m.hessian.norm(), 0.0);
      }
    // Zero for parallel edges, and one for a zero-length rest edge.
    const Vec3 a0 = vec(0, 0, 0), a1 = vec(1, 0, 0);
    EXPECT_EQ(
        edge_edge_mollifier(a0, a1, vec(0, 1, 0), vec(2, 1, 0), 1e-3).value,
        0.0);
    EXPECT_EQ(
        edge_edge_mollifier(a0, a1, vec(0, 1, 0), vec(0, 1, 1), 0.0).value,
        1.0);
  }

  // Edges a = (0,0,0)-(1,0,0) and b at angle theta, one above: c = sin^2.
  EdgeEdgeMollifier
  mollifier_at_angle(const double theta, const double threshold)
  {
    return edge_edge_mollifier(vec(0, 0, 0),
                               vec(1, 0, 0),
                               vec(0.2, 0, 1),
                               vec(0.2 + std::cos(theta), std::sin(theta), 1),
                               threshold);
  }

  TEST(EdgeEdgeMollifier, ContinuouslyDifferentiableAtTheThreshold)
  {
    const double threshold = 1e-3;
    const double theta     = std::asin(std::sqrt(threshold));
    // Below: m -> 1 quadratically and its gradient -> 0 linearly in the gap
    // 1 - c / eps_x; above: exactly 1 and 0.
    for (const double gap : {1e-2, 1e-4, 1e-6})
      {
        const double below = std::asin(std::sqrt(threshold * (1 - gap)));
        const auto   m     = mollifier_at_angle(below, threshold);
        EXPECT_NEAR(m.value, 1.0, 2 * gap * gap);
        // |dm/dx| = 2 gap / eps_x |dc/dx| <= 2 gap / eps_x (2 sin theta).
        EXPECT_LE(m.gradient.norm(),
                  2 * gap / threshold * 4 * std::sqrt(threshold));
        EXPECT_GT(m.gradient.norm(),
                  0.1 * gap / threshold * std::sqrt(threshold));
      }
    const auto above = mollifier_at_angle(theta * (1 + 1e-9), threshold);
    EXPECT_EQ(above.value, 1.0);
    EXPECT_EQ(above.gradient.norm(), 0.0);
  }

  TEST(EdgeEdgeMollifier, DerivativesMatchFiniteDifferences)
  {
    std::mt19937 rng(43);
    double       worst_g = 0, worst_h = 0, worst_ratio = 0;
    unsigned int n_checked = 0;
    for (unsigned int i = 0; i < 300; ++i)
      {
        // Nearly parallel edges with c / eps_x in (0.05, 0.95).
        const Vec3 a0 = random_vector<3>(rng, -1, 1),
                   a1 = random_vector<3>(rng, -1, 1);
        const Vec3 b0 = random_vector<3>(rng, -1, 1);
        const Vec3 b1 =
            b0 + (a1 - a0) * 0.8 + random_vector<3>(rng, -0.04, 0.04);
        const double threshold = edge_edge_mollifier_threshold(a0, a1, b0, b1);
        const double c =
            dealii::cross_product_3d(a1 - a0, b1 - b0).norm_square();
        if ((a1 - a0).norm() < 0.3 || c < 0.05 * threshold ||
            c > 0.95 * threshold)
          continue;
        const Tensor<1, 12> x        = four(a0, a1, b0, b1);
        const auto          evaluate = [&](const Tensor<1, 12> &y) {
          return edge_edge_mollifier(vertex<3>(y, 0),
                                     vertex<3>(y, 1),
                                     vertex<3>(y, 2),
                                     vertex<3>(y, 3),
                                     threshold);
        };
        const auto   m = evaluate(x);
        const double L = size_of<3, 12>(x), h = 1e-6 * L;
        double       e_g = 0, e_h = 0;
        for (unsigned int j = 0; j < 12; ++j)
          {
            Tensor<1, 12> plus = x, minus = x;
            plus[j] += h;
            minus[j] -= h;
            const double step = plus[j] - minus[j];
            const auto   mp = evaluate(plus), mm = evaluate(minus);
            e_g = std::max(
                e_g, std::abs((mp.value - mm.value) / step - m.gradient[j]));
            for (unsigned int k = 0; k < 12; ++k)
              e_h = std::max(e_h,
                             std::abs((mp.gradient[k] - mm.gradient[k]) / step -
                                      m.hessian[k][j]));
          }
        // Along one coordinate c = |u x v|^2 is quadratic (u, v are affine
        // in it, n = u x v is linear in each) and m is quadratic in c, so
        // the truncation terms are, with m'' = -2 / eps_x^2, |dc| from the
        // gradient (grad m = m'(c) grad c) and the entries of the Hessian
        // and third derivatives of c bounded by C2 = 4 (|u|^2 + |v|^2) and
        // C3 = 8 (|u| + |v|):
        //   gradient: h^2 / 6  3 |m''| |dc| C2,
        //   Hessian:  h^2 / 6  3 |m''| (C2^2 + |dc| C3);
        // round-off: x = c / eps_x loses eps |u| |v| / |n| (n's
        // cancellation), so eps (1 + |u| |v| / |n|) times m ~ 1 and times
        // |grad m|, over h.
        const Vec3   u = a1 - a0, v = b1 - b0;
        const double x_c = c / threshold, m1 = 2 * (1 - x_c) / threshold;
        const double m2    = 2 / (threshold * threshold);
        const double dc    = max_abs(m.gradient) / m1;
        const double C2    = 4 * (u.norm_square() + v.norm_square());
        const double C3    = 8 * (u.norm() + v.norm());
        const double loss  = 1 + u.norm() * v.norm() / std::sqrt(c);
        const double est_g = h * h / 6 * 3 * m2 * dc * C2 + 4 * eps * loss / h;
        const double est_h = h * h / 6 * 3 * m2 * (C2 * C2 + dc * C3) +
                             4 * eps * loss * max_abs(m.gradient) / h;
        EXPECT_LE(e_g, safety * est_g) << i;
        EXPECT_LE(e_h, safety * est_h) << i;
        worst_g     = std::max(worst_g, e_g / max_abs(m.gradient));
        worst_h     = std::max(worst_h, e_h / m.hessian.norm());
        worst_ratio = std::max({worst_ratio, e_g / est_g, e_h / est_h});
        ++n_checked;
      }
    EXPECT_GE(n_checked, 20u);
    std::cout << "mollifier: max |FD - gradient| / |gradient| = " << worst_g
              << ", max |FD - Hessian| / |Hessian| = " << worst_h
              << ", largest error / estimate " << worst_ratio << " over "
              << n_checked << " configurations\n";
  }
} // namespace
