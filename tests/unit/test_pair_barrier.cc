// IPC's barrier between surface primitives (issue 24): two boxes' surfaces
// (the surface of a Q1 box mesh and a copy of it, shifted to within d_hat
// and perturbed at random), and two rectangles in 2D. The gradient of the
// whole barrier against central differences of its value, and its Hessian
// (the sum of the pair blocks) against central differences of the
// gradient; the weights sum to the surface's area (edges: the area too);
// pairs beyond d_hat add nothing; a pair at distance 0 is infeasible.

#include <vbe/energy/contact_candidates.h>
#include <vbe/energy/pair_barrier.h>
#include <vbe/experiment/scene.h>
#include <vbe/fem/contact_surface.h>

#include <deal.II/lac/full_matrix.h>

#include "two_box_surfaces.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace
{
  using namespace vbe;

  template <int dim>
  std::vector<dealii::Point<dim>>
  perturbed(const ContactSurface<dim> &s, std::mt19937 &rng, const double a)
  {
    std::uniform_real_distribution<double> u(-a, a);
    std::vector<dealii::Point<dim>>        x;
    for (const auto &v : s.vertices)
      {
        dealii::Point<dim> p = v.X;
        for (unsigned int d = 0; d < dim; ++d)
          p[d] += u(rng);
        x.push_back(p);
      }
    return x;
  }

  template <int dim>
  void
  check_derivatives(const double gap, const double d_hat)
  {
    dealii::Tensor<1, dim> shift;
    shift[dim - 1] = (dim == 2 ? 0.5 : 0.4) + gap;
    shift[0]       = 0.13; // so that edges and vertices do not line up
    const auto         surface = vbe_test::two_box_surfaces<dim>(shift);
    const auto         weights = surface_weights(surface);
    std::mt19937       rng(3);
    const auto         x = perturbed(surface, rng, 0.2 * gap);
    const auto         candidates =
      find_contact_candidates(surface, x, x, 2 * d_hat, false);
    const double kappa = 1e5;
    const auto   b0 = evaluate_pair_barrier(surface, weights, candidates, x,
                                          d_hat, kappa, true);
    ASSERT_TRUE(b0.feasible);
    ASSERT_GT(b0.hessian.size(), 4u) << "too few active pairs to test";
    ASSERT_LT(b0.min_distance, d_hat);

    const unsigned int n = x.size() * dim;
    dealii::FullMatrix<double> H(n, n);
    for (const auto &block : b0.hessian)
      for (unsigned int i = 0; i < block.vertices.size() * dim; ++i)
        for (unsigned int j = 0; j < block.vertices.size() * dim; ++j)
          H(block.vertices[i / dim] * dim + i % dim,
            block.vertices[j / dim] * dim + j % dim) += block.hessian[i][j];

    // Central differences at h = 1e-7 of a length scale gap: truncation
    // O(h^2 f''') and round-off O(eps f / h), both far below the
    // tolerances, which are relative to the largest entry.
    const double h = 1e-7 * gap;
    double g_scale = 0, h_scale = 0;
    for (unsigned int i = 0; i < n; ++i)
      {
        g_scale = std::max(g_scale, std::abs(b0.gradient[i / dim][i % dim]));
        for (unsigned int j = 0; j < n; ++j)
          h_scale = std::max(h_scale, std::abs(H(i, j)));
      }
    double g_error = 0, h_error = 0;
    for (unsigned int i = 0; i < n; ++i)
      {
        auto xp = x, xm = x;
        xp[i / dim][i % dim] += h;
        xm[i / dim][i % dim] -= h;
        const auto bp = evaluate_pair_barrier(surface, weights, candidates, xp,
                                              d_hat, kappa, false);
        const auto bm = evaluate_pair_barrier(surface, weights, candidates, xm,
                                              d_hat, kappa, false);
        g_error = std::max(g_error, std::abs((bp.value - bm.value) / (2 * h) -
                                             b0.gradient[i / dim][i % dim]));
        for (unsigned int j = 0; j < n; ++j)
          h_error = std::max(
            h_error, std::abs((bp.gradient[j / dim][j % dim] -
                               bm.gradient[j / dim][j % dim]) / (2 * h) -
                              H(j, i)));
      }
    std::cout << dim << "D: " << b0.hessian.size() << " active pairs, min d "
              << b0.min_distance << "; max |FD - grad| / max |grad| "
              << g_error / g_scale << ", Hessian " << h_error / h_scale << '\n';
    EXPECT_LT(g_error, 1e-5 * g_scale);
    EXPECT_LT(h_error, 1e-5 * h_scale);
  }

  TEST(PairBarrier, DerivativesTwoBoxes3D)
  {
    check_derivatives<3>(0.01, 0.02);
  }

  TEST(PairBarrier, DerivativesTwoRectangles2D)
  {
    check_derivatives<2>(0.01, 0.02);
  }

  TEST(PairBarrier, WeightsAndRange)
  {
    const auto surface = vbe_test::two_box_surfaces<3>(dealii::Tensor<1, 3>({0, 0, 1.0}));
    const auto w       = surface_weights(surface);
    double     vertex = 0, edge = 0;
    for (const double a : w.vertex)
      vertex += a;
    for (const double a : w.edge)
      edge += a;
    const double area = 2 * 2 * (0.5 + 0.4 * 0.5 + 0.4);
    EXPECT_NEAR(vertex, area, 1e-12);
    EXPECT_NEAR(edge, area, 1e-12);

    // The boxes 0.6 apart: every candidate of d_hat = 0.1 is beyond it.
    std::vector<dealii::Point<3>> x;
    for (const auto &v : surface.vertices)
      x.push_back(v.X);
    const auto all = find_contact_candidates(surface, x, x, 1.0, false);
    ASSERT_FALSE(all.vertex_face.empty());
    const auto far = evaluate_pair_barrier(surface, w, all, x, 0.1, 1e5, true);
    EXPECT_EQ(far.value, 0.0);
    EXPECT_TRUE(far.hessian.empty());
    EXPECT_NEAR(far.min_distance, 0.6, 1e-12);

    // A vertex of the upper box moved onto the lower box's top: d = 0.
    auto touching = x;
    const auto n  = surface.vertices.size() / 2;
    for (std::size_t v = n; v < x.size(); ++v)
      touching[v][2] -= 0.6;
    const auto c = find_contact_candidates(surface, touching, touching, 0.1, false);
    const auto b = evaluate_pair_barrier(surface, w, c, touching, 0.1, 1e5, false);
    EXPECT_FALSE(b.feasible);
    EXPECT_TRUE(std::isinf(b.value));
  }
} // namespace
