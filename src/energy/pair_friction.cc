#include <vbe/energy/friction_smoothing.h>
#include <vbe/energy/log_barrier.h>
#include <vbe/energy/pair_friction.h>
#include <vbe/energy/primitive_distance.h>

#include <cmath>

namespace vbe
{
  namespace
  {
    // The pair of @p vertices with closest-point weights @p c, squared
    // distance s and barrier weight w (times the mollifier) at x_n, if it
    // is active: lambda = -kappa w b'(d).
    template <int dim, int n>
    void
    add_lagged(std::vector<FrictionPair<dim>>        &pairs,
               const std::array<unsigned int, n>     &vertices,
               const std::array<double, n>           &c,
               const double                           s,
               const double                           w,
               const std::vector<dealii::Point<dim>> &x_n,
               const double                           d_hat,
               const double                           kappa)
    {
      if (!(s > 0) || !(s < d_hat * d_hat))
        return;
      FrictionPair<dim>      pair;
      dealii::Tensor<1, dim> q;
      for (unsigned int k = 0; k < n; ++k)
        {
          pair.vertices[k] = vertices[k];
          pair.weights[k]  = c[k];
          q += c[k] * x_n[vertices[k]];
        }
      const double length = q.norm();
      if (!(length > 0))
        return;
      pair.normal       = q / length;
      pair.normal_force = -kappa * w * log_barrier(std::sqrt(s), d_hat)[1];
      if (pair.normal_force > 0)
        pairs.push_back(pair);
    }
  } // namespace

  template <int dim>
  std::vector<FrictionPair<dim>>
  lag_friction_pairs(const ContactSurface<dim>             &surface,
                     const SurfaceWeights<dim>             &weights,
                     const ContactCandidates               &candidates,
                     const std::vector<dealii::Point<dim>> &x,
                     const double                           d_hat,
                     const double                           kappa)
  {
    std::vector<FrictionPair<dim>> pairs;
    for (const auto &[p, f] : candidates.vertex_face)
      {
        const auto &t = surface.faces[f];
        if constexpr (dim == 3)
          {
            const auto c = point_triangle_case(x[p], x[t[0]], x[t[1]], x[t[2]]);
            add_lagged<3, 4>(
                pairs,
                {{p, t[0], t[1], t[2]}},
                point_triangle_weights(x[p], x[t[0]], x[t[1]], x[t[2]], c),
                point_triangle_squared_distance(
                    x[p], x[t[0]], x[t[1]], x[t[2]], c),
                weights.vertex[p],
                x,
                d_hat,
                kappa);
          }
        else
          {
            const auto c = point_edge_case<2>(x[p], x[t[0]], x[t[1]]);
            add_lagged<2, 3>(
                pairs,
                {{p, t[0], t[1]}},
                point_edge_weights<2>(x[p], x[t[0]], x[t[1]], c),
                point_edge_squared_distance<2>(x[p], x[t[0]], x[t[1]], c),
                weights.vertex[p],
                x,
                d_hat,
                kappa);
          }
      }
    if constexpr (dim == 3)
      for (const auto &[a, b] : candidates.edge_edge)
        {
          const auto &ea = surface.edges[a], &eb = surface.edges[b];
          const auto c = edge_edge_case(x[ea[0]], x[ea[1]], x[eb[0]], x[eb[1]]);
          // The mollified barrier m b pushes along the normal with m b'
          // (IPC's normal force of the pair; m's own gradient b dm is
          // not a normal force and is left out).
          const double eps_x = 1e-3 * weights.edge_rest_length_squared[a] *
                               weights.edge_rest_length_squared[b];
          const double m =
              edge_edge_mollifier(x[ea[0]], x[ea[1]], x[eb[0]], x[eb[1]], eps_x)
                  .value;
          add_lagged<3, 4>(
              pairs,
              {{ea[0], ea[1], eb[0], eb[1]}},
              edge_edge_weights(x[ea[0]], x[ea[1]], x[eb[0]], x[eb[1]], c),
              edge_edge_squared_distance(
                  x[ea[0]], x[ea[1]], x[eb[0]], x[eb[1]], c),
              0.5 * (weights.edge[a] + weights.edge[b]) * m,
              x,
              d_hat,
              kappa);
        }
    return pairs;
  }

  template <int dim>
  PairFriction<dim>
  evaluate_pair_friction(const std::vector<FrictionPair<dim>>  &pairs,
                         const std::vector<dealii::Point<dim>> &x,
                         const std::vector<dealii::Point<dim>> &x_n,
                         const double                           mu,
                         const double                           eps,
                         const bool                             with_hessian,
                         const bool                             keep_pairs)
  {
    constexpr int     n = FrictionPair<dim>::n_vertices;
    PairFriction<dim> out;
    out.gradient.assign(x.size(), dealii::Tensor<1, dim>());
    for (const auto &pair : pairs)
      {
        // The closest points' relative slip, in the lagged tangent plane.
        dealii::Tensor<1, dim> slip;
        for (unsigned int k = 0; k < n; ++k)
          slip +=
              pair.weights[k] * (x[pair.vertices[k]] - x_n[pair.vertices[k]]);
        slip -= (slip * pair.normal) * pair.normal;
        const SmoothedNorm f = smoothed_norm(slip.norm(), eps);
        const double       s = mu * pair.normal_force;
        out.value += s * f.f0;
        out.magnitude += std::abs(s * f.f0);
        for (unsigned int k = 0; k < n; ++k)
          out.gradient[pair.vertices[k]] +=
              (s * f.f1_over_y * pair.weights[k]) * slip;
        if (keep_pairs)
          {
            PairGradient<dim> kept;
            kept.vertices = pair.vertices;
            for (unsigned int k = 0; k < n; ++k)
              kept.gradient[k] = (s * f.f1_over_y * pair.weights[k]) * slip;
            out.pairs.push_back(kept);
          }
        if (!with_hessian)
          continue;
        dealii::Tensor<2, dim> M; // d^2 (mu lambda f0) / d slip^2
        for (unsigned int a = 0; a < dim; ++a)
          for (unsigned int b = 0; b < dim; ++b)
            M[a][b] = s * (f.f1_over_y * ((a == b ? 1.0 : 0.0) -
                                          pair.normal[a] * pair.normal[b]) +
                           f.h * slip[a] * slip[b]);
        typename PairBarrier<dim>::Block block;
        block.vertices = pair.vertices;
        for (unsigned int k = 0; k < n; ++k)
          for (unsigned int l = 0; l < n; ++l)
            for (unsigned int a = 0; a < dim; ++a)
              for (unsigned int b = 0; b < dim; ++b)
                block.hessian[k * dim + a][l * dim + b] =
                    pair.weights[k] * pair.weights[l] * M[a][b];
        out.hessian.push_back(block);
      }
    return out;
  }

  template std::vector<FrictionPair<2>>
  lag_friction_pairs(const ContactSurface<2> &,
                     const SurfaceWeights<2> &,
                     const ContactCandidates &,
                     const std::vector<dealii::Point<2>> &,
                     double,
                     double);
  template std::vector<FrictionPair<3>>
  lag_friction_pairs(const ContactSurface<3> &,
                     const SurfaceWeights<3> &,
                     const ContactCandidates &,
                     const std::vector<dealii::Point<3>> &,
                     double,
                     double);
  template PairFriction<2>
  evaluate_pair_friction(const std::vector<FrictionPair<2>> &,
                         const std::vector<dealii::Point<2>> &,
                         const std::vector<dealii::Point<2>> &,
                         double,
                         double,
                         bool,
                         bool);
  template PairFriction<3>
  evaluate_pair_friction(const std::vector<FrictionPair<3>> &,
                         const std::vector<dealii::Point<3>> &,
                         const std::vector<dealii::Point<3>> &,
                         double,
                         double,
                         bool,
                         bool);
} // namespace vbe
