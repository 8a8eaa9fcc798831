#pragma once

#include <deal.II/base/tensor.h>
#include <deal.II/grid/manifold.h>

#include <memory>

namespace vbe
{
  /**
   * @brief A manifold moved rigidly: y = R x + s.
   *
   * A generator attaches manifolds that describe the body where it made it
   * (a sphere about the centre it was given); Mesh/Bodies then rotates and
   * shifts the body's vertices, which moves no manifold. This one asks
   * the generator's manifold in the body's original place and maps the
   * answer back, so refinement and curved mappings follow the moved body.
   */
  template <int dim>
  class PlacedManifold : public dealii::Manifold<dim>
  {
  public:
    /** @p rotation must be orthogonal (the inverse is its transpose). */
    PlacedManifold(const dealii::Manifold<dim> &original,
                   const dealii::Tensor<2, dim> &rotation,
                   const dealii::Tensor<1, dim> &shift);

    std::unique_ptr<dealii::Manifold<dim>>
    clone() const override;

    dealii::Point<dim>
    get_intermediate_point(const dealii::Point<dim> &p1,
                           const dealii::Point<dim> &p2,
                           const double              w) const override;

    dealii::Point<dim>
    get_new_point(const dealii::ArrayView<const dealii::Point<dim>> &points,
                  const dealii::ArrayView<const double> &weights) const override;

    void
    get_new_points(const dealii::ArrayView<const dealii::Point<dim>> &points,
                   const dealii::Table<2, double>                    &weights,
                   dealii::ArrayView<dealii::Point<dim>> new_points) const override;

    dealii::Point<dim>
    project_to_manifold(const dealii::ArrayView<const dealii::Point<dim>> &points,
                        const dealii::Point<dim> &candidate) const override;

    dealii::Tensor<1, dim>
    get_tangent_vector(const dealii::Point<dim> &x1,
                       const dealii::Point<dim> &x2) const override;

  private:
    dealii::Point<dim>
    to_original(const dealii::Point<dim> &placed) const;

    dealii::Point<dim>
    to_placed(const dealii::Point<dim> &original) const;

    std::vector<dealii::Point<dim>>
    to_original(const dealii::ArrayView<const dealii::Point<dim>> &placed) const;

    std::unique_ptr<const dealii::Manifold<dim>> original;
    dealii::Tensor<2, dim>                       rotation;
    dealii::Tensor<1, dim>                       shift;
  };
} // namespace vbe
