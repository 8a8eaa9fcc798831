#pragma once

#include <vbe/fem/discretization.h>

#include <deal.II/base/point.h>

#include <vector>

namespace vbe
{
  /**
   * @brief Displacement at fixed reference points, on any number of ranks:
   * each point is evaluated by the one rank that owns the cell around it.
   */
  template <int dim>
  class Probes
  {
  public:
    /** Throws InputError naming @p scene_file if a point is outside the mesh. */
    Probes(const Discretization<dim>                &discretization,
           const std::vector<std::vector<double>> &points,
           const std::string                        &scene_file);

    std::size_t
    size() const
    {
      return points.size();
    }

    /** Displacement at every point, the same on every rank. */
    std::vector<dealii::Tensor<1, dim>>
    evaluate(const VectorType &u) const;

  private:
    const Discretization<dim>   &disc;
    std::vector<dealii::Point<dim>> points;
    // For the points this rank owns: the cell and the point in its
    // reference coordinates.
    std::vector<typename dealii::DoFHandler<dim>::active_cell_iterator> cells;
    std::vector<dealii::Point<dim>> reference_points;
    std::vector<bool>               owned;
  };
} // namespace vbe
