#pragma once

#include <vbe/energy/contact_candidates.h>
#include <vbe/fem/contact_surface.h>

#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <array>
#include <vector>

namespace vbe
{
  /** One active pair's share of a gradient, on its vertices (the force it
   * exerts on each is minus this): what the resultants per body pair are
   * summed from (energy/contact_forces.h). */
  template <int dim>
  struct PairGradient
  {
    static constexpr int n_vertices = dim == 3 ? 4 : 3;
    std::array<unsigned int, n_vertices>           vertices;
    std::array<dealii::Tensor<1, dim>, n_vertices> gradient;
  };

  /**
   * @brief IPC's barrier between the primitives of a contact surface (issue
   * 24), at given vertex positions: the surface-level mathematics that the
   * energy term between bodies assembles.
   *
   *   B(x) = kappa [ sum_(p,t) w_p b(d_pt(x)) + sum_(a,b) w_a m_ab(x) b(d_ab(x)) ]
   *
   * over the candidate vertex-triangle (2D: vertex-segment) and edge-edge
   * pairs closer than d_hat, with b the log barrier of log_barrier.h on the
   * unsquared distance d = sqrt(s) (the obstacle term's b, so d_hat and
   * kappa mean the same in both), s the squared distance of
   * primitive_distance.h and m IPC's mollifier of nearly parallel edges.
   * The weights make the sum a quadrature of the surface: w_p is a third of
   * the area of the triangles around vertex p (2D: half the length of its
   * segments), w_ab the mean over the two edges of a third of the area of
   * the triangles beside each, both on the reference surface.
   */
  template <int dim>
  struct PairBarrier
  {
    static constexpr int n_vertices    = dim == 3 ? 4 : 3;
    static constexpr int n_coordinates = n_vertices * dim;

    /** One active pair's Hessian, on its vertices' coordinates. */
    struct Block
    {
      std::array<unsigned int, n_vertices>     vertices;
      dealii::Tensor<2, n_coordinates, double> hessian;
    };

    double                              value    = 0.0;
    bool                                feasible = true; // no d = 0
    std::vector<dealii::Tensor<1, dim>> gradient;        // per vertex
    std::vector<Block>                  hessian;         // active pairs
    double                              min_distance = -1; // -1: no pair
    /** Each active pair's gradient, if asked for (keep_pairs). */
    std::vector<PairGradient<dim>>      pairs;
  };

  /** The quadrature weights of the reference surface. */
  template <int dim>
  struct SurfaceWeights
  {
    std::vector<double> vertex; // per surface vertex
    std::vector<double> edge;   // per surface edge (3D)
    /** eps_x of the mollifier per candidate pair is made of these rest
     * lengths: |edge|^2 at the reference. */
    std::vector<double> edge_rest_length_squared;
  };

  template <int dim>
  SurfaceWeights<dim>
  surface_weights(const ContactSurface<dim> &surface);

  /**
   * B at positions @p x (per surface vertex) over @p candidates, with its
   * gradient and, if @p with_hessian, the Hessian blocks of the active
   * pairs; with @p keep_pairs also each active pair's gradient.
   */
  template <int dim>
  PairBarrier<dim>
  evaluate_pair_barrier(const ContactSurface<dim>             &surface,
                        const SurfaceWeights<dim>             &weights,
                        const ContactCandidates               &candidates,
                        const std::vector<dealii::Point<dim>> &x,
                        double                                 d_hat,
                        double                                 kappa,
                        bool                                   with_hessian,
                        bool                                   keep_pairs = false);
} // namespace vbe
