#include <vbe/energy/continuous_collision.h>
#include <vbe/energy/primitive_distance.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace vbe
{
  namespace
  {
    // ACCD on n vertices, the first n_first of them one primitive; distance
    // gives the squared distance of a configuration.
    template <int dim, std::size_t n, typename Distance>
    double
    additive_ccd(std::array<dealii::Tensor<1, dim>, n>        x,
                 std::array<dealii::Tensor<1, dim>, n>        dx,
                 const unsigned int                           n_first,
                 const CollisionSettings                     &settings,
                 const Distance                              &distance)
    {
      constexpr double no_contact = std::numeric_limits<double>::infinity();
      dealii::Tensor<1, dim> mean;
      for (const auto &d : dx)
        mean += d;
      mean /= double(n);
      double first = 0.0, second = 0.0;
      for (unsigned int i = 0; i < n; ++i)
        {
          dx[i] -= mean;
          (i < n_first ? first : second) =
            std::max(i < n_first ? first : second, dx[i].norm());
        }
      const double bound = first + second; // max rate of approach
      if (!(bound > 0.0))
        return no_contact; // rigid relative motion: no distance changes
      double d = std::sqrt(distance(x));
      if (!(d > 0.0))
        return 0.0; // already touching: no free step
      const double stop = settings.separation * d;
      double       t    = 0.0;
      double       step = (1.0 - settings.separation) * d / bound;
      for (unsigned int it = 0; it < settings.max_iterations; ++it)
        {
          for (unsigned int i = 0; i < n; ++i)
            x[i] += step * dx[i];
          d = std::sqrt(distance(x));
          if (t > 0.0 && d < stop)
            return t; // the free path ends here (d >= stop at t)
          t += step;
          if (t > settings.t_max)
            return no_contact;
          // The first step may not stop: it started at the full distance.
          step = 0.9 * d / bound;
        }
      return t;
    }
  } // namespace

  double
  point_triangle_time_of_impact(const std::array<dealii::Tensor<1, 3>, 4> &x,
                                const std::array<dealii::Tensor<1, 3>, 4> &dx,
                                const CollisionSettings &settings)
  {
    return additive_ccd<3, 4>(x, dx, 1, settings, [](const auto &y) {
      return point_triangle_squared_distance(y[0], y[1], y[2], y[3]);
    });
  }

  double
  edge_edge_time_of_impact(const std::array<dealii::Tensor<1, 3>, 4> &x,
                           const std::array<dealii::Tensor<1, 3>, 4> &dx,
                           const CollisionSettings &settings)
  {
    return additive_ccd<3, 4>(x, dx, 2, settings, [](const auto &y) {
      return edge_edge_squared_distance(y[0], y[1], y[2], y[3]);
    });
  }

  template <int dim>
  double
  point_edge_time_of_impact(const std::array<dealii::Tensor<1, dim>, 3> &x,
                            const std::array<dealii::Tensor<1, dim>, 3> &dx,
                            const CollisionSettings &settings)
  {
    return additive_ccd<dim, 3>(x, dx, 1, settings, [](const auto &y) {
      return point_edge_squared_distance<dim>(y[0], y[1], y[2]);
    });
  }

  template double
  point_edge_time_of_impact<2>(const std::array<dealii::Tensor<1, 2>, 3> &,
                               const std::array<dealii::Tensor<1, 2>, 3> &,
                               const CollisionSettings &);
  template double
  point_edge_time_of_impact<3>(const std::array<dealii::Tensor<1, 3>, 3> &,
                               const std::array<dealii::Tensor<1, 3>, 3> &,
                               const CollisionSettings &);
} // namespace vbe
