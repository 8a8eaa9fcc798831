#pragma once

#include <deal.II/base/tensor.h>

#include <array>

namespace vbe
{
  /**
   * @brief Continuous collision detection of surface primitives moving
   * linearly, x(t) = x + t dx for t in [0, t_max]: additive CCD (ACCD; Li,
   * Kaufman and Jiang, "Codimensional incremental potential contact",
   * 2021).
   *
   * Why ACCD: it is conservative by construction, not by tolerance. The
   * motion is made relative (the mean displacement of the pair's vertices
   * subtracted, which changes no distance), and l = max |dx_i| over the
   * first primitive + max |dx_j| over the second bounds how fast their
   * distance d can shrink: by at most l per unit of t. Advancing t by
   * (1 - s) d / l therefore never reaches contact; the loop stops when d
   * has fallen below s times its start (a time of impact, reported early)
   * or t passes t_max (no contact). Root-finding CCD (the coplanarity
   * cubic) is exact in exact arithmetic but can report late in floating
   * point, which an energy with a log barrier cannot afford.
   *
   * Each returns the time t in [0, t_max] up to which the path is free,
   * or +infinity if the primitives stay apart on all of [0, t_max].
   */
  struct CollisionSettings
  {
    double t_max = 1.0;
    /** s: the fraction of the starting distance at which the time of
     * impact is reported (IPC's default 0.1; smaller reports later, closer
     * to the true contact, in more iterations). */
    double separation = 0.1;
    /** Bound on the iterations; reaching it reports the time so far
     * (still conservative). */
    unsigned int max_iterations = 10000;
  };

  double
  point_triangle_time_of_impact(const std::array<dealii::Tensor<1, 3>, 4> &x,
                                const std::array<dealii::Tensor<1, 3>, 4> &dx,
                                const CollisionSettings &settings = {});

  double
  edge_edge_time_of_impact(const std::array<dealii::Tensor<1, 3>, 4> &x,
                           const std::array<dealii::Tensor<1, 3>, 4> &dx,
                           const CollisionSettings &settings = {});

  /** 2D point against segment (and the 3D one, for tests of both). */
  template <int dim>
  double
  point_edge_time_of_impact(const std::array<dealii::Tensor<1, dim>, 3> &x,
                            const std::array<dealii::Tensor<1, dim>, 3> &dx,
                            const CollisionSettings &settings = {});
} // namespace vbe
