// IPC's lagged friction between surface primitives (issue 24,
// energy/pair_friction.h). The closest-point weights reproduce each case's
// squared distance and its gradient 2 c_k q; D's gradient and Hessian
// against central differences in every point-edge, point-triangle and
// edge-edge case, with the slip inside the smoothing (y < eps) and beyond
// it; every pair block positive semi-definite; no slip (also a rigid
// translation of the pair, or a move along the normal) gives no force, and
// a tangential slip beyond eps gives mu lambda against it on the point,
// balanced by the other feature (the forces sum to zero); the lagged
// lambda is the barrier's normal force (2D, no mollifier: their forces are
// equal vertex by vertex). The global term on the squashed box (self
// contact): gradient and Hessian on the global vectors against central
// differences, on 1 and 2 ranks (unit_contact_surface_np2).

#include <vbe/energy/pair_friction.h>
#include <vbe/energy/surface_friction_term.h>

#include "primitive_pairs.h"
#include "squashed_box.h"
#include "two_box_surfaces.h"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>

namespace
{
  using namespace vbe;
  using namespace vbe_test;

  // The closest-point weights of a packed configuration's case.
  template <int dim>
  std::array<double, 3>
  weights_of(const PointEdgePair<dim> &,
             const Tensor<1, 3 * dim> &x,
             const PointEdgeCase       c)
  {
    return point_edge_weights<dim>(
        vertex<dim>(x, 0), vertex<dim>(x, 1), vertex<dim>(x, 2), c);
  }
  std::array<double, 4>
  weights_of(const PointTrianglePair &,
             const Tensor<1, 12>    &x,
             const PointTriangleCase c)
  {
    return point_triangle_weights(
        vertex<3>(x, 0), vertex<3>(x, 1), vertex<3>(x, 2), vertex<3>(x, 3), c);
  }
  std::array<double, 4>
  weights_of(const EdgeEdgePair &, const Tensor<1, 12> &x, const EdgeEdgeCase c)
  {
    return edge_edge_weights(
        vertex<3>(x, 0), vertex<3>(x, 1), vertex<3>(x, 2), vertex<3>(x, 3), c);
  }

  Tensor<1, 12>
  random_configuration(const PointTrianglePair &, std::mt19937 &rng)
  {
    return random_point_triangle(rng, 1.0);
  }
  Tensor<1, 12>
  random_configuration(const EdgeEdgePair &, std::mt19937 &rng)
  {
    return random_edge_edge(rng, 1.0, 0.01);
  }
  template <int dim>
  Tensor<1, 3 * dim>
  random_configuration(const PointEdgePair<dim> &, std::mt19937 &rng)
  {
    return random_point_edge<dim>(rng, 1.0);
  }

  template <int dim, int n>
  std::vector<dealii::Point<dim>>
  points(const Tensor<1, n> &x)
  {
    std::vector<dealii::Point<dim>> p(n / dim);
    for (unsigned int k = 0; k < n / dim; ++k)
      p[k] = dealii::Point<dim>(vertex<dim>(x, k));
    return p;
  }

  // One pair of vertices 0, 1, ... lagged at x_n with lambda = 1.3.
  template <typename Pair>
  FrictionPair<Pair::space>
  lagged_pair(const Pair &pair, const Tensor<1, Pair::n> &x_n)
  {
    constexpr int          dim = Pair::space;
    FrictionPair<dim>      f;
    const auto             c = Pair::classify(x_n);
    const auto             w = weights_of(pair, x_n, c);
    dealii::Tensor<1, dim> q;
    for (unsigned int k = 0; k < Pair::n / dim; ++k)
      {
        f.vertices[k] = k;
        f.weights[k]  = w[k];
        q += w[k] * vertex<dim>(x_n, k);
      }
    f.normal       = q / q.norm();
    f.normal_force = 1.3;
    return f;
  }

  template <typename Pair>
  void
  check_weights(const unsigned int seed)
  {
    constexpr int dim = Pair::space;
    const Pair    pair;
    std::mt19937  rng(seed);
    std::set<int> seen;
    for (int trial = 0; trial < 3000; ++trial)
      {
        const auto x = random_configuration(pair, rng);
        const auto c = Pair::classify(x);
        seen.insert(static_cast<int>(c));
        const auto             d = Pair::evaluate(x, c);
        const auto             w = weights_of(pair, x, c);
        dealii::Tensor<1, dim> q;
        double                 sum = 0;
        for (unsigned int k = 0; k < Pair::n / dim; ++k)
          {
            q += w[k] * vertex<dim>(x, k);
            sum += w[k];
          }
        const double size = size_of<dim>(x);
        EXPECT_NEAR(q.norm_square(), d.value, 1e-12 * size * size);
        EXPECT_NEAR(sum, 0.0, 1e-14); // a translation moves no closest point
        for (unsigned int k = 0; k < Pair::n / dim; ++k)
          for (unsigned int i = 0; i < dim; ++i)
            EXPECT_NEAR(d.gradient[dim * k + i], 2 * w[k] * q[i], 1e-12 * size);
      }
    EXPECT_EQ(seen.size(), static_cast<std::size_t>(Pair::n_cases));
  }

  TEST(PairFriction, ClosestPointWeightsInEveryCase)
  {
    check_weights<PointEdgePair<2>>(1);
    check_weights<PointEdgePair<3>>(2);
    check_weights<PointTrianglePair>(3);
    check_weights<EdgeEdgePair>(4);
  }

  // The pair block as a matrix on the pair's coordinates.
  template <int dim>
  Eigen::MatrixXd
  block_matrix(const typename PairBarrier<dim>::Block &b)
  {
    constexpr int   n = PairBarrier<dim>::n_coordinates;
    Eigen::MatrixXd H(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        H(i, j) = b.hessian[i][j];
    return H;
  }

  /**
   * D of one lagged pair at x = x_n + a dx, a set so that the tangential
   * slip is @p y_over_eps eps: the gradient against central differences of
   * D, the Hessian against central differences of the gradient, and the
   * block's eigenvalues >= -1e-12 of its scale. h = 1e-5 of the slip:
   * truncation (h / y)^2 = 1e-10, round-off of the slip (1e-16 of the
   * coordinates over h = 3e-9 at eps = 1e-3 and y = 0.3 eps) 3e-8,
   * relative; tolerance 1e-6.
   */
  template <typename Pair>
  void
  check_pair_derivatives(const unsigned int seed, const double y_over_eps)
  {
    constexpr int    dim = Pair::space;
    constexpr int    n   = Pair::n;
    const Pair       pair;
    const double     mu = 0.4, eps = 1e-3;
    std::mt19937     rng(seed);
    std::vector<int> count(Pair::n_cases, 0);
    for (int trial = 0; trial < 20000; ++trial)
      {
        const auto x_n = random_configuration(pair, rng);
        const auto c   = Pair::classify(x_n);
        if (count[static_cast<int>(c)] >= 3 ||
            Pair::evaluate(x_n, c).value < 1e-4)
          continue;
        ++count[static_cast<int>(c)];
        const std::vector<FrictionPair<dim>> pairs = {lagged_pair(pair, x_n)};
        const auto                           xn    = points<dim>(x_n);
        // A random move, scaled to the wanted tangential slip.
        Tensor<1, n>           dx = random_vector<n>(rng, -1, 1);
        dealii::Tensor<1, dim> slip;
        for (unsigned int k = 0; k < n / dim; ++k)
          slip += pairs[0].weights[k] * vertex<dim>(dx, k);
        slip -= (slip * pairs[0].normal) * pairs[0].normal;
        dx *= y_over_eps * eps / slip.norm();
        const Tensor<1, n> x0 = x_n + dx;
        const auto         f0 =
            evaluate_pair_friction(pairs, points<dim>(x0), xn, mu, eps, true);
        ASSERT_EQ(f0.hessian.size(), 1u);
        const Eigen::MatrixXd H       = block_matrix<dim>(f0.hessian[0]);
        const double          h       = 1e-5 * y_over_eps * eps;
        double                g_scale = 0, g_error = 0, h_error = 0;
        for (unsigned int i = 0; i < n; ++i)
          g_scale = std::max(g_scale, std::abs(f0.gradient[i / dim][i % dim]));
        for (unsigned int i = 0; i < n; ++i)
          {
            Tensor<1, n> xp = x0, xm = x0;
            xp[i] += h;
            xm[i] -= h;
            const auto fp = evaluate_pair_friction(
                pairs, points<dim>(xp), xn, mu, eps, false);
            const auto fm = evaluate_pair_friction(
                pairs, points<dim>(xm), xn, mu, eps, false);
            g_error = std::max(g_error,
                               std::abs((fp.value - fm.value) / (2 * h) -
                                        f0.gradient[i / dim][i % dim]));
            for (unsigned int j = 0; j < n; ++j)
              h_error = std::max(h_error,
                                 std::abs((fp.gradient[j / dim][j % dim] -
                                           fm.gradient[j / dim][j % dim]) /
                                              (2 * h) -
                                          H(j, i)));
          }
        // The Hessian's scale is mu lambda c^2 / y (zero in 2D above eps,
        // where f0 = |s| is linear along the one tangent).
        const double h_scale =
            std::max(H.cwiseAbs().maxCoeff(), g_scale / (y_over_eps * eps));
        EXPECT_LT(g_error, 1e-6 * g_scale) << "case " << static_cast<int>(c);
        EXPECT_LT(h_error, 1e-6 * h_scale) << "case " << static_cast<int>(c);
        EXPECT_LT((H - H.transpose()).cwiseAbs().maxCoeff(), 1e-14 * h_scale);
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(H);
        EXPECT_GE(eigen.eigenvalues().minCoeff(), -1e-12 * h_scale);
      }
    for (int k = 0; k < Pair::n_cases; ++k)
      EXPECT_EQ(count[k], 3) << "case " << k << " not reached";
  }

  TEST(PairFriction, DerivativesInEveryCaseBelowEps)
  {
    check_pair_derivatives<PointEdgePair<2>>(11, 0.3);
    check_pair_derivatives<PointTrianglePair>(12, 0.3);
    check_pair_derivatives<EdgeEdgePair>(13, 0.3);
  }

  TEST(PairFriction, DerivativesInEveryCaseAboveEps)
  {
    check_pair_derivatives<PointEdgePair<2>>(21, 3.0);
    check_pair_derivatives<PointTrianglePair>(22, 3.0);
    check_pair_derivatives<EdgeEdgePair>(23, 3.0);
  }

  // A point above a triangle's interior (face case), and an edge crossing
  // above another (line-line), and a point above a segment in 2D: moved
  // as a whole, along the normal, and tangentially.
  template <typename Pair>
  void
  check_forces(const Tensor<1, Pair::n> &x_n, const Tensor<1, Pair::n> &slide)
  {
    constexpr int                        dim = Pair::space;
    constexpr int                        n   = Pair::n;
    const Pair                           pair;
    const double                         mu = 0.4, eps = 1e-3;
    const auto                           lagged = lagged_pair(pair, x_n);
    const std::vector<FrictionPair<dim>> pairs  = {lagged};
    const auto                           xn     = points<dim>(x_n);
    const auto                           force  = [&](const Tensor<1, n> &x) {
      return evaluate_pair_friction(pairs, points<dim>(x), xn, mu, eps, false)
          .gradient;
    };
    Tensor<1, n> rigid, normal;
    for (unsigned int k = 0; k < n / dim; ++k)
      for (unsigned int i = 0; i < dim; ++i)
        {
          rigid[dim * k + i] = 0.1 * (i + 1);
          // Only the first feature's vertices move along the normal.
          normal[dim * k + i] =
              lagged.weights[k] > 0 ? 0.3 * eps * lagged.normal[i] : 0.0;
        }
    for (const Tensor<1, n> &dx : {Tensor<1, n>(), rigid, normal})
      for (const auto &g : force(x_n + dx))
        EXPECT_LT(g.norm(), 1e-12) << "a move without slip is resisted";
    // A tangential slip of 5 eps of the closest points.
    const auto             g      = force(x_n + slide);
    const double           lambda = lagged.normal_force;
    dealii::Tensor<1, dim> slip, total;
    for (unsigned int k = 0; k < n / dim; ++k)
      {
        slip += lagged.weights[k] * vertex<dim>(slide, k);
        total += g[k];
      }
    ASSERT_NEAR(slip.norm(), 5 * eps, 1e-15);
    EXPECT_LT(total.norm(), 1e-14 * mu * lambda); // action and reaction
    // The force on the first feature, minus the gradient over its
    // vertices' weights: mu lambda against the slip.
    dealii::Tensor<1, dim> on_first;
    for (unsigned int k = 0; k < n / dim; ++k)
      if (lagged.weights[k] > 0)
        on_first -= g[k];
    const dealii::Tensor<1, dim> expected = -mu * lambda * slip / slip.norm();
    EXPECT_LT((on_first - expected).norm(), 1e-12 * mu * lambda)
        << on_first << " against " << expected;
    // Below eps the force is the fraction f1(y / eps) of it.
    const auto             g_small = force(x_n + 0.1 * slide); // y = eps / 2
    dealii::Tensor<1, dim> small;
    for (unsigned int k = 0; k < n / dim; ++k)
      if (lagged.weights[k] > 0)
        small -= g_small[k];
    EXPECT_NEAR(small.norm(), mu * lambda * 0.75, 1e-12 * mu * lambda);
  }

  TEST(PairFriction, ForceIsMuLambdaAgainstTheSlip)
  {
    // Point (0.2, 0.3, 0.01) over the triangle (0,0,0) (1,0,0) (0,1,0),
    // sliding with the triangle still.
    check_forces<PointTrianglePair>(
        four(vec(0.2, 0.3, 0.01), vec(0, 0, 0), vec(1, 0, 0), vec(0, 1, 0)),
        four(vec(3e-3, 4e-3, 0), vec(0, 0, 0), vec(0, 0, 0), vec(0, 0, 0)));
    // The triangle sliding under the point: the slip has the other sign.
    check_forces<PointTrianglePair>(
        four(vec(0.2, 0.3, 0.01), vec(0, 0, 0), vec(1, 0, 0), vec(0, 1, 0)),
        four(vec(0, 0, 0),
             vec(3e-3, 4e-3, 0),
             vec(3e-3, 4e-3, 0),
             vec(3e-3, 4e-3, 0)));
    // Edge a along x at z = 0.01 over edge b along y, a sliding along
    // (1, 1) / sqrt(2).
    const double s = 5e-3 / std::sqrt(2.0);
    check_forces<EdgeEdgePair>(
        four(vec(-0.5, 0.1, 0.01),
             vec(0.5, 0.1, 0.01),
             vec(0.2, -0.5, 0),
             vec(0.2, 0.5, 0)),
        four(vec(s, s, 0), vec(s, s, 0), vec(0, 0, 0), vec(0, 0, 0)));
    // 2D: a point 0.01 over a segment, sliding along it.
    check_forces<PointEdgePair<2>>(
        pack<2, 3>({{Tensor<1, 2>({0.3, 0.01}),
                     Tensor<1, 2>({0, 0}),
                     Tensor<1, 2>({1, 0})}}),
        pack<2, 3>(
            {{Tensor<1, 2>({5e-3, 0}), Tensor<1, 2>(), Tensor<1, 2>()}}));
  }

  // The lagged lambda is the barrier's normal force: in 2D (no mollifier)
  // the forces lambda c_k n of the pairs equal minus the barrier's
  // gradient at every vertex.
  TEST(PairFriction, NormalForceIsTheBarriers)
  {
    const double         gap = 0.01, d_hat = 0.02, kappa = 1e5;
    dealii::Tensor<1, 2> shift({0.13, 0.5 + gap});
    const auto           surface = two_box_surfaces<2>(shift);
    const auto           weights = surface_weights(surface);
    std::mt19937         rng(5);
    std::uniform_real_distribution<double> u(-0.2 * gap, 0.2 * gap);
    std::vector<dealii::Point<2>>          x;
    for (const auto &v : surface.vertices)
      x.push_back(v.X + dealii::Tensor<1, 2>({u(rng), u(rng)}));
    const auto candidates =
        find_contact_candidates(surface, x, x, d_hat, false);
    const auto barrier = evaluate_pair_barrier(
        surface, weights, candidates, x, d_hat, kappa, false);
    const auto pairs =
        lag_friction_pairs(surface, weights, candidates, x, d_hat, kappa);
    ASSERT_GT(pairs.size(), 4u);
    std::vector<dealii::Tensor<1, 2>> force(x.size());
    for (const auto &p : pairs)
      for (unsigned int k = 0; k < 3; ++k)
        force[p.vertices[k]] += p.normal_force * p.weights[k] * p.normal;
    double scale = 0, error = 0;
    for (std::size_t k = 0; k < x.size(); ++k)
      {
        scale = std::max(scale, barrier.gradient[k].norm());
        error = std::max(error, (force[k] + barrier.gradient[k]).norm());
      }
    EXPECT_GT(scale, 0.0);
    EXPECT_LT(error, 1e-12 * scale);
  }

  // The global term on the squashed box: lagged at s.u, evaluated at s.u
  // plus a random move of about eps, so that the pairs' slips fall on
  // both sides of eps.
  TEST(SurfaceFrictionTerm, DerivativesSelfContact)
  {
    SquashedBox s;
    const auto  contact = std::make_shared<SurfaceContactTerm<3>>(
        s.disc, s.parameters, 1e6, true);
    SurfaceFrictionTerm<3> term(contact, 0.4, 0.1);
    const VectorType       u_n = s.u;
    term.begin_step(u_n, 0.01); // eps = 1e-3 m
    ASSERT_GT(term.pairs().size(), 4u);
    {
      // No slip, no force.
      const auto c = term.evaluate(
          s.u, EvaluationLevel::gradient, HessianProjection::none);
      for (const auto &[dof, value] : c.gradient)
        EXPECT_EQ(value, 0.0) << "dof " << dof;
    }
    std::mt19937 rng(8);
    VectorType   move = s.random_direction(rng);
    move *= 1e-3;
    s.u.add(1.0, move);
    {
      // The pairs' slips fall on both sides of eps.
      const auto   x = contact->positions(s.u), x_n = contact->positions(u_n);
      unsigned int below = 0, above = 0;
      for (const auto &p : term.pairs())
        {
          dealii::Tensor<1, 3> slip;
          for (unsigned int k = 0; k < 4; ++k)
            slip += p.weights[k] * (x[p.vertices[k]] - x_n[p.vertices[k]]);
          slip -= (slip * p.normal) * p.normal;
          (slip.norm() < 1e-3 ? below : above) += 1;
        }
      EXPECT_GT(below, 0u);
      EXPECT_GT(above, 0u);
    }

    VectorType g;
    MatrixType H;
    s.disc.reinit_vector(g);
    s.disc.reinit_matrix(H, term.couplings(s.u));
    const auto v =
        term.evaluate(s.u, EvaluationLevel::hessian, HessianProjection::none);
    ASSERT_TRUE(pattern_holds(v, H));
    add_contribution(v, &g, &H);
    g.compress(dealii::VectorOperation::add);
    H.compress(dealii::VectorOperation::add);
    ASSERT_GT(v.value, 0.0);
    // Friction within one body is internal: no resultant on it.
    double scale = 0;
    for (const auto &[dof, value] : v.gradient)
      scale = std::max(scale, std::abs(value));
    for (const auto &f : term.body_forces(s.u))
      EXPECT_LT(f.norm(), 1e-12 * scale);
    expect_derivatives_match(
        s,
        g,
        H,
        [&](const VectorType &x, VectorType &gradient) {
          const auto c = term.evaluate(
              x, EvaluationLevel::gradient, HessianProjection::none);
          add_contribution(c, &gradient, nullptr);
          gradient.compress(dealii::VectorOperation::add);
          return c.value;
        },
        9,
        5,
        1e-14);
  }
} // namespace
