#pragma once

#include <deal.II/base/tensor.h>

#include <array>

/**
 * @file
 * Squared distances between surface primitives, with exact gradients and
 * Hessians: the distances of IPC's barrier between bodies (Li et al. 2020).
 *
 * Each pair is split into cases by the closest features; within a case the
 * squared distance is one smooth formula, |q|^2 with q the vector between
 * the closest point of one feature's affine hull (point, line, plane) and
 * the other's:
 *
 * - point-edge (2D and 3D): point-point (p to e0 or e1) where the
 *   projection of p on the edge's line falls outside the edge, point-line
 *   inside it.
 * - point-triangle (3D): point-plane where the projection of p on the
 *   triangle's plane falls inside the triangle (its barycentric
 *   coordinates, as signed areas, all >= 0); otherwise point-line for the
 *   edge with p beyond its line and within its strip, else point-point for
 *   the vertex whose wedge holds p (the Voronoi regions of the projection).
 *   A triangle with sin^2 of its angle at t0 below 1e-16 (flat to
 *   round-off) has no face case: the nearest of its edges is taken.
 * - edge-edge (3D): line-line where the closest points of the two lines
 *   lie inside both edges; otherwise the endpoint-to-edge pair (4
 *   point-line, 4 point-point) whose two points are each the other's
 *   closest. Edges with sin^2 of their angle below 1e-16 count as parallel
 *   and skip the line-line case (it divides by |ea x eb|^2); the endpoint
 *   cases then differ from the true distance by at most 1e-16 times the
 *   squared edge length.
 *
 * The classification uses sign tests (first order in the coordinates), not
 * comparisons of candidate distances (which differ at second order near a
 * switch and would misplace it by sqrt(eps) times the size).
 *
 * Where it is smooth: each case's formula is C-infinity where it is defined
 * (edge of nonzero length, non-flat triangle, non-parallel lines). The
 * classified distance is continuous everywhere and C1 across case
 * boundaries (the closest points move continuously, and the gradient is
 * 2 q times each vertex's weight in the closest points); its Hessian jumps
 * there. At parallel edges (and flat triangles) the distance is continuous
 * but not C1, as the closest pair's weights on the vertices jump: IPC
 * multiplies the edge-edge barrier by edge_edge_mollifier(), which
 * vanishes there.
 *
 * Derivatives are with respect to the pair's coordinates in argument order,
 * dim entries per vertex: (p, t0, t1, t2), (ea0, ea1, eb0, eb1), (p, e0,
 * e1). The functions allocate nothing. A case passed explicitly is
 * evaluated as given, outside its region too (a caller may keep a case
 * fixed); it must then be defined there.
 */

namespace vbe
{
  /** The feature of an edge (e0, e1) closest to a point. */
  enum class PointEdgeCase : unsigned char
  {
    vertex_0,
    vertex_1,
    edge // interior: point-line
  };

  /** The feature of a triangle (t0, t1, t2) closest to a point. */
  enum class PointTriangleCase : unsigned char
  {
    vertex_0,
    vertex_1,
    vertex_2,
    edge_01, // interior of the edge t0 t1: point-line
    edge_12,
    edge_20,
    face // interior: point-plane
  };

  /** The closest features of two edges (ea0, ea1) and (eb0, eb1). */
  enum class EdgeEdgeCase : unsigned char
  {
    a0_b0, // endpoint to endpoint: point-point
    a0_b1,
    a1_b0,
    a1_b1,
    a0_edge_b, // endpoint ea0 to the interior of edge b: point-line
    a1_edge_b,
    edge_a_b0, // endpoint eb0 to the interior of edge a
    edge_a_b1,
    edge_a_edge_b // both interiors: line-line
  };

  /**
   * @brief A squared distance with its derivatives in the pair's
   * n_coordinates coordinates, and the case that was evaluated.
   */
  template <int n_coordinates, typename Case> struct SquaredDistance
  {
    double                                   value = 0.0;
    dealii::Tensor<1, n_coordinates, double> gradient;
    dealii::Tensor<2, n_coordinates, double> hessian; // symmetric
    Case                                     closest{};
  };

  template <int dim>
  using PointEdgeDistance     = SquaredDistance<3 * dim, PointEdgeCase>;
  using PointTriangleDistance = SquaredDistance<12, PointTriangleCase>;
  using EdgeEdgeDistance      = SquaredDistance<12, EdgeEdgeCase>;

  /** Which feature of the edge is closest to @p p. */
  template <int dim>
  PointEdgeCase
  point_edge_case(const dealii::Tensor<1, dim> &p,
                  const dealii::Tensor<1, dim> &e0,
                  const dealii::Tensor<1, dim> &e1);

  /** The squared distance of case @p closest (value only). */
  template <int dim>
  double
  point_edge_squared_distance(const dealii::Tensor<1, dim> &p,
                              const dealii::Tensor<1, dim> &e0,
                              const dealii::Tensor<1, dim> &e1,
                              PointEdgeCase                 closest);

  /** The squared distance of @p p to the edge (value only). */
  template <int dim>
  double
  point_edge_squared_distance(const dealii::Tensor<1, dim> &p,
                              const dealii::Tensor<1, dim> &e0,
                              const dealii::Tensor<1, dim> &e1);

  /** Case @p closest with gradient and Hessian in (p, e0, e1). */
  template <int dim>
  PointEdgeDistance<dim>
  point_edge_distance(const dealii::Tensor<1, dim> &p,
                      const dealii::Tensor<1, dim> &e0,
                      const dealii::Tensor<1, dim> &e1,
                      PointEdgeCase                 closest);

  /** The classified squared distance with its derivatives. */
  template <int dim>
  PointEdgeDistance<dim>
  point_edge_distance(const dealii::Tensor<1, dim> &p,
                      const dealii::Tensor<1, dim> &e0,
                      const dealii::Tensor<1, dim> &e1);

  /** Which feature of the triangle is closest to @p p. */
  PointTriangleCase
  point_triangle_case(const dealii::Tensor<1, 3> &p,
                      const dealii::Tensor<1, 3> &t0,
                      const dealii::Tensor<1, 3> &t1,
                      const dealii::Tensor<1, 3> &t2);

  /** The squared distance of case @p closest (value only). */
  double
  point_triangle_squared_distance(const dealii::Tensor<1, 3> &p,
                                  const dealii::Tensor<1, 3> &t0,
                                  const dealii::Tensor<1, 3> &t1,
                                  const dealii::Tensor<1, 3> &t2,
                                  PointTriangleCase           closest);

  /** The squared distance of @p p to the triangle (value only). */
  double
  point_triangle_squared_distance(const dealii::Tensor<1, 3> &p,
                                  const dealii::Tensor<1, 3> &t0,
                                  const dealii::Tensor<1, 3> &t1,
                                  const dealii::Tensor<1, 3> &t2);

  /** Case @p closest with gradient and Hessian in (p, t0, t1, t2). */
  PointTriangleDistance
  point_triangle_distance(const dealii::Tensor<1, 3> &p,
                          const dealii::Tensor<1, 3> &t0,
                          const dealii::Tensor<1, 3> &t1,
                          const dealii::Tensor<1, 3> &t2,
                          PointTriangleCase           closest);

  /** The classified squared distance with its derivatives. */
  PointTriangleDistance
  point_triangle_distance(const dealii::Tensor<1, 3> &p,
                          const dealii::Tensor<1, 3> &t0,
                          const dealii::Tensor<1, 3> &t1,
                          const dealii::Tensor<1, 3> &t2);

  /** Which features of the two edges are closest. */
  EdgeEdgeCase
  edge_edge_case(const dealii::Tensor<1, 3> &ea0,
                 const dealii::Tensor<1, 3> &ea1,
                 const dealii::Tensor<1, 3> &eb0,
                 const dealii::Tensor<1, 3> &eb1);

  /** The squared distance of case @p closest (value only). */
  double
  edge_edge_squared_distance(const dealii::Tensor<1, 3> &ea0,
                             const dealii::Tensor<1, 3> &ea1,
                             const dealii::Tensor<1, 3> &eb0,
                             const dealii::Tensor<1, 3> &eb1,
                             EdgeEdgeCase                closest);

  /** The squared distance between the two edges (value only). */
  double
  edge_edge_squared_distance(const dealii::Tensor<1, 3> &ea0,
                             const dealii::Tensor<1, 3> &ea1,
                             const dealii::Tensor<1, 3> &eb0,
                             const dealii::Tensor<1, 3> &eb1);

  /** Case @p closest with gradient and Hessian in (ea0, ea1, eb0, eb1). */
  EdgeEdgeDistance
  edge_edge_distance(const dealii::Tensor<1, 3> &ea0,
                     const dealii::Tensor<1, 3> &ea1,
                     const dealii::Tensor<1, 3> &eb0,
                     const dealii::Tensor<1, 3> &eb1,
                     EdgeEdgeCase                closest);

  /** The classified squared distance with its derivatives. */
  EdgeEdgeDistance
  edge_edge_distance(const dealii::Tensor<1, 3> &ea0,
                     const dealii::Tensor<1, 3> &ea1,
                     const dealii::Tensor<1, 3> &eb0,
                     const dealii::Tensor<1, 3> &eb1);

  /**
   * @name Closest-point weights
   * The weights c_k of case @p closest, one per vertex of the pair in
   * argument order: the vector between the closest points is
   * q = sum_k c_k x_k (first feature's point minus the second's), and the
   * squared distance's gradient is 2 c_k q at vertex k. For the point
   * cases c_p = 1 and the feature's barycentric coordinates with a minus
   * (face: 1, b1 + b2 - 1, -b1, -b2); for edge-edge (1 - s, s, t - 1, -t);
   * vertices outside the case get 0. IPC's friction lags them at x_n: the
   * relative slip of the closest points is sum_k c_k (x_k - x_k^n).
   */
  ///@{
  template <int dim>
  std::array<double, 3>
  point_edge_weights(const dealii::Tensor<1, dim> &p,
                     const dealii::Tensor<1, dim> &e0,
                     const dealii::Tensor<1, dim> &e1,
                     PointEdgeCase                 closest);

  std::array<double, 4>
  point_triangle_weights(const dealii::Tensor<1, 3> &p,
                         const dealii::Tensor<1, 3> &t0,
                         const dealii::Tensor<1, 3> &t1,
                         const dealii::Tensor<1, 3> &t2,
                         PointTriangleCase           closest);

  std::array<double, 4>
  edge_edge_weights(const dealii::Tensor<1, 3> &ea0,
                    const dealii::Tensor<1, 3> &ea1,
                    const dealii::Tensor<1, 3> &eb0,
                    const dealii::Tensor<1, 3> &eb1,
                    EdgeEdgeCase                closest);
  ///@}

  /** IPC's edge-edge mollifier with its derivatives in (ea0, ea1, eb0,
   * eb1). */
  struct EdgeEdgeMollifier
  {
    double                value = 1.0;
    dealii::Tensor<1, 12> gradient;
    dealii::Tensor<2, 12> hessian; // symmetric
  };

  /**
   * IPC's threshold eps_x = 1e-3 |ea0 - ea1|^2 |eb0 - eb1|^2 of the
   * mollifier, from the edges' rest positions (so that it does not change
   * during a solve).
   */
  double
  edge_edge_mollifier_threshold(const dealii::Tensor<1, 3> &ea0_rest,
                                const dealii::Tensor<1, 3> &ea1_rest,
                                const dealii::Tensor<1, 3> &eb0_rest,
                                const dealii::Tensor<1, 3> &eb1_rest);

  /**
   * @brief m(c) = (2 - c / eps_x) c / eps_x for c < eps_x and 1 from
   * eps_x on, of c = |(ea1 - ea0) x (eb1 - eb0)|^2, with gradient and
   * Hessian in (ea0, ea1, eb0, eb1). m is C1 at c = eps_x (m' = 0 there)
   * and vanishes for parallel edges, where the edge-edge distance is not
   * C1; IPC's edge-edge barrier is m(c) b(d).
   * @param threshold eps_x, from edge_edge_mollifier_threshold().
   */
  EdgeEdgeMollifier
  edge_edge_mollifier(const dealii::Tensor<1, 3> &ea0,
                      const dealii::Tensor<1, 3> &ea1,
                      const dealii::Tensor<1, 3> &eb0,
                      const dealii::Tensor<1, 3> &eb1,
                      double                      threshold);
} // namespace vbe
