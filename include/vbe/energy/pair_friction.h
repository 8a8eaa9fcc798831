#pragma once

#include <vbe/energy/contact_candidates.h>
#include <vbe/energy/pair_barrier.h>
#include <vbe/fem/contact_surface.h>

#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <array>
#include <vector>

namespace vbe
{
  /**
   * @brief What IPC's friction lags of one active pair of surface
   * primitives at x_n (Li et al. 2020, section 5): the pairs of
   * pair_barrier.h (vertex-triangle and edge-edge; 2D: vertex-segment)
   * closer than d_hat at the start of the step.
   */
  template <int dim> struct FrictionPair
  {
    static constexpr int n_vertices = PairBarrier<dim>::n_vertices;

    /** The pair's surface vertices, in the order of primitive_distance.h. */
    std::array<unsigned int, n_vertices> vertices;
    /** The closest points' weights c_k at x_n (primitive_distance.h): the
     * relative slip of the closest points is sum_k c_k (x_k - x_k^n). */
    std::array<double, n_vertices> weights;
    /** q / |q| at x_n, q = sum_k c_k x_k^n the vector between the closest
     * points; the tangent plane is P = I - n n^T. */
    dealii::Tensor<1, dim> normal;
    /** lambda = -kappa w b'(d) at x_n (times the mollifier m for an
     * edge-edge pair): the magnitude of the pair's normal force. */
    double normal_force = 0.0;
  };

  /**
   * The friction pairs at @p x_n: every candidate at a distance 0 < d <
   * @p d_hat, with the barrier's weights w and stiffness @p kappa (so
   * lambda is the force the barrier term of @p weights exerts along the
   * pair's normal).
   */
  template <int dim>
  std::vector<FrictionPair<dim>>
  lag_friction_pairs(const ContactSurface<dim>             &surface,
                     const SurfaceWeights<dim>             &weights,
                     const ContactCandidates               &candidates,
                     const std::vector<dealii::Point<dim>> &x_n,
                     double                                 d_hat,
                     double                                 kappa);

  /** D with its gradient per surface vertex and the pairs' Hessians. */
  template <int dim> struct PairFriction
  {
    double                                        value     = 0.0;
    double                                        magnitude = 0.0;
    std::vector<dealii::Tensor<1, dim>>           gradient; // per vertex
    std::vector<typename PairBarrier<dim>::Block> hessian;
    /** Each pair's gradient, if asked for (keep_pairs). */
    std::vector<PairGradient<dim>>                pairs;
  };

  /**
   * IPC's lagged friction potential between surfaces at positions @p x:
   *
   *   D(x) = sum over @p pairs of mu lambda f0(|P sum_k c_k (x_k - x_k^n)|)
   *
   * with f0 the smoothing of friction_smoothing.h of width @p eps = eps_v
   * dt. Its gradient on vertex k is mu lambda (f1/y) c_k s (s the slip in
   * the tangent plane, y = |s|), and the Hessian block of vertices k, l is
   * mu lambda c_k c_l ((f1/y) P + h s s^T): positive semi-definite as it
   * stands (friction_smoothing.h), so no projection is needed. With
   * @p keep_pairs also each pair's gradient.
   */
  template <int dim>
  PairFriction<dim>
  evaluate_pair_friction(const std::vector<FrictionPair<dim>>  &pairs,
                         const std::vector<dealii::Point<dim>> &x,
                         const std::vector<dealii::Point<dim>> &x_n,
                         double                                 mu,
                         double                                 eps,
                         bool                                   with_hessian,
                         bool keep_pairs = false);
} // namespace vbe
