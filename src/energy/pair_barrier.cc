#include <vbe/energy/log_barrier.h>
#include <vbe/energy/pair_barrier.h>
#include <vbe/energy/primitive_distance.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace vbe
{
  namespace
  {
    // b(sqrt(s)) and its first two derivatives in s (chain rule through
    // the square root; s > 0 wherever b is evaluated).
    std::array<double, 3>
    barrier_of_squared(const double s, const double d_hat)
    {
      const double d = std::sqrt(s);
      const auto   b = log_barrier(d, d_hat);
      return {{b[0], b[1] / (2 * d),
               (b[2] - b[1] / d) / (4 * s)}};
    }

    // Adds w (value, gradient, Hessian) of one pair, f = w m b(s), given
    // s with its derivatives and the mollifier m with its own.
    template <int dim, int n>
    void
    add_pair(PairBarrier<dim>                                    &out,
             const std::array<unsigned int, n / dim>             &vertices,
             const double                                         weight,
             const double                                         s,
             const dealii::Tensor<1, n>                          &ds,
             const dealii::Tensor<2, n>                          &dds,
             const double                                         m,
             const dealii::Tensor<1, n>                          *dm,
             const dealii::Tensor<2, n>                          *ddm,
             const double                                         d_hat,
             const bool                                           with_hessian,
             const bool                                           keep_pair)
    {
      const auto b = barrier_of_squared(s, d_hat);
      out.value += weight * m * b[0];
      dealii::Tensor<1, n> g = (weight * m * b[1]) * ds;
      if (dm)
        g += (weight * b[0]) * *dm;
      for (unsigned int k = 0; k < n / dim; ++k)
        for (unsigned int d = 0; d < dim; ++d)
          out.gradient[vertices[k]][d] += g[k * dim + d];
      if (keep_pair)
        {
          PairGradient<dim> pair;
          for (unsigned int k = 0; k < n / dim; ++k)
            {
              pair.vertices[k] = vertices[k];
              for (unsigned int d = 0; d < dim; ++d)
                pair.gradient[k][d] = g[k * dim + d];
            }
          out.pairs.push_back(pair);
        }
      if (!with_hessian)
        return;
      typename PairBarrier<dim>::Block block;
      for (unsigned int k = 0; k < n / dim; ++k)
        block.vertices[k] = vertices[k];
      block.hessian = (weight * m * b[2]) * dealii::outer_product(ds, ds) +
                      (weight * m * b[1]) * dds;
      if (dm)
        block.hessian += weight * (b[1] * (dealii::outer_product(*dm, ds) +
                                           dealii::outer_product(ds, *dm)) +
                                   b[0] * *ddm);
      out.hessian.push_back(block);
    }

  } // namespace

  template <int dim>
  SurfaceWeights<dim>
  surface_weights(const ContactSurface<dim> &surface)
  {
    SurfaceWeights<dim> w;
    w.vertex.assign(surface.vertices.size(), 0.0);
    w.edge.assign(surface.edges.size(), 0.0);
    for (const auto &e : surface.edges)
      w.edge_rest_length_squared.push_back(
        (surface.vertices[e[0]].X - surface.vertices[e[1]].X).norm_square());
    for (const auto &f : surface.faces)
      {
        const auto &X = [&](const unsigned int k) -> const dealii::Point<dim> & {
          return surface.vertices[f[k]].X;
        };
        double size;
        if constexpr (dim == 3)
          size = 0.5 * dealii::cross_product_3d(X(1) - X(0), X(2) - X(0)).norm();
        else
          size = (X(1) - X(0)).norm();
        for (unsigned int k = 0; k < dim; ++k)
          w.vertex[f[k]] += size / dim;
        if constexpr (dim == 3)
          for (unsigned int k = 0; k < 3; ++k)
            {
              const std::array<unsigned int, 2> e = {
                std::min(f[k], f[(k + 1) % 3]), std::max(f[k], f[(k + 1) % 3])};
              const auto it =
                std::lower_bound(surface.edges.begin(), surface.edges.end(), e);
              w.edge[it - surface.edges.begin()] += size / 3;
            }
      }
    return w;
  }

  namespace
  {
    // What the pair loops share: the inputs, the result and the smallest
    // squared distance seen.
    template <int dim>
    struct PairSums
    {
      const ContactSurface<dim>             &surface;
      const SurfaceWeights<dim>             &weights;
      const std::vector<dealii::Point<dim>> &x;
      const double                           d_hat;
      const bool                             with_hessian;
      const bool                             keep_pairs;
      PairBarrier<dim>                       out;
      double s_min = std::numeric_limits<double>::infinity();

      // Whether a pair at squared distance s is active; d = 0 makes the
      // barrier infinite: infeasible.
      bool
      active(const double s)
      {
        s_min = std::min(s_min, s);
        if (s >= d_hat * d_hat)
          return false;
        if (!(s > 0))
          out.feasible = false;
        return s > 0;
      }

      void
      add_vertex_face(const unsigned int p, const unsigned int f)
      {
        const auto &face = surface.faces[f];
        if constexpr (dim == 3)
          {
            const auto c = point_triangle_case(x[p], x[face[0]], x[face[1]],
                                               x[face[2]]);
            if (!active(point_triangle_squared_distance(
                  x[p], x[face[0]], x[face[1]], x[face[2]], c)))
              return;
            const auto d = point_triangle_distance(x[p], x[face[0]],
                                                   x[face[1]], x[face[2]], c);
            add_pair<3, 12>(out, {p, face[0], face[1], face[2]},
                            weights.vertex[p], d.value, d.gradient, d.hessian,
                            1.0, nullptr, nullptr, d_hat, with_hessian, keep_pairs);
          }
        else
          {
            const auto c = point_edge_case<2>(x[p], x[face[0]], x[face[1]]);
            if (!active(point_edge_squared_distance<2>(x[p], x[face[0]],
                                                       x[face[1]], c)))
              return;
            const auto d =
              point_edge_distance<2>(x[p], x[face[0]], x[face[1]], c);
            add_pair<2, 6>(out, {p, face[0], face[1]}, weights.vertex[p],
                           d.value, d.gradient, d.hessian, 1.0, nullptr,
                           nullptr, d_hat, with_hessian, keep_pairs);
          }
      }

      void
      add_edge_edge(const unsigned int a, const unsigned int b)
      {
        if constexpr (dim == 3)
          {
            const auto &ea = surface.edges[a], &eb = surface.edges[b];
            const auto  c =
              edge_edge_case(x[ea[0]], x[ea[1]], x[eb[0]], x[eb[1]]);
            if (!active(edge_edge_squared_distance(x[ea[0]], x[ea[1]],
                                                   x[eb[0]], x[eb[1]], c)))
              return;
            const double eps_x = 1e-3 * weights.edge_rest_length_squared[a] *
                                 weights.edge_rest_length_squared[b];
            const auto m = edge_edge_mollifier(x[ea[0]], x[ea[1]], x[eb[0]],
                                               x[eb[1]], eps_x);
            const auto d =
              edge_edge_distance(x[ea[0]], x[ea[1]], x[eb[0]], x[eb[1]], c);
            const bool mollified = m.value < 1.0;
            add_pair<3, 12>(out, {ea[0], ea[1], eb[0], eb[1]},
                            0.5 * (weights.edge[a] + weights.edge[b]), d.value,
                            d.gradient, d.hessian, m.value,
                            mollified ? &m.gradient : nullptr,
                            mollified ? &m.hessian : nullptr, d_hat,
                            with_hessian, keep_pairs);
          }
      }
    };
  } // namespace

  template <int dim>
  PairBarrier<dim>
  evaluate_pair_barrier(const ContactSurface<dim>             &surface,
                        const SurfaceWeights<dim>             &weights,
                        const ContactCandidates               &candidates,
                        const std::vector<dealii::Point<dim>> &x,
                        const double                           d_hat,
                        const double                           kappa,
                        const bool                             with_hessian,
                        const bool                             keep_pairs)
  {
    PairSums<dim> sums{surface, weights, x, d_hat, with_hessian, keep_pairs,
                       {}};
    sums.out.gradient.assign(x.size(), dealii::Tensor<1, dim>());
    for (const auto &[p, f] : candidates.vertex_face)
      sums.add_vertex_face(p, f);
    for (const auto &[a, b] : candidates.edge_edge)
      sums.add_edge_edge(a, b);

    PairBarrier<dim> &out = sums.out;
    out.value *= kappa;
    for (auto &g : out.gradient)
      g *= kappa;
    for (auto &block : out.hessian)
      block.hessian *= kappa;
    for (auto &pair : out.pairs)
      for (auto &g : pair.gradient)
        g *= kappa;
    if (std::isfinite(sums.s_min))
      out.min_distance = std::sqrt(sums.s_min);
    if (!out.feasible)
      out.value = std::numeric_limits<double>::infinity();
    return out;
  }

  template SurfaceWeights<2>
  surface_weights(const ContactSurface<2> &);
  template SurfaceWeights<3>
  surface_weights(const ContactSurface<3> &);
  template PairBarrier<2>
  evaluate_pair_barrier(const ContactSurface<2> &, const SurfaceWeights<2> &,
                        const ContactCandidates &,
                        const std::vector<dealii::Point<2>> &, double, double,
                        bool, bool);
  template PairBarrier<3>
  evaluate_pair_barrier(const ContactSurface<3> &, const SurfaceWeights<3> &,
                        const ContactCandidates &,
                        const std::vector<dealii::Point<3>> &, double, double,
                        bool, bool);
} // namespace vbe
