#include <vbe/fem/placed_manifold.h>

namespace vbe
{
  template <int dim>
  PlacedManifold<dim>::PlacedManifold(const dealii::Manifold<dim>  &original,
                                      const dealii::Tensor<2, dim> &rotation,
                                      const dealii::Tensor<1, dim> &shift)
    : original(original.clone())
    , rotation(rotation)
    , shift(shift)
  {}

  template <int dim>
  std::unique_ptr<dealii::Manifold<dim>>
  PlacedManifold<dim>::clone() const
  {
    return std::make_unique<PlacedManifold<dim>>(*original, rotation, shift);
  }

  template <int dim>
  dealii::Point<dim>
  PlacedManifold<dim>::to_original(const dealii::Point<dim> &placed) const
  {
    return dealii::Point<dim>(dealii::transpose(rotation) * (placed - shift));
  }

  template <int dim>
  dealii::Point<dim>
  PlacedManifold<dim>::to_placed(const dealii::Point<dim> &original) const
  {
    return dealii::Point<dim>(rotation * original + shift);
  }

  template <int dim>
  std::vector<dealii::Point<dim>>
  PlacedManifold<dim>::to_original(
    const dealii::ArrayView<const dealii::Point<dim>> &placed) const
  {
    std::vector<dealii::Point<dim>> points;
    points.reserve(placed.size());
    for (const auto &p : placed)
      points.push_back(to_original(p));
    return points;
  }

  template <int dim>
  dealii::Point<dim>
  PlacedManifold<dim>::get_intermediate_point(const dealii::Point<dim> &p1,
                                              const dealii::Point<dim> &p2,
                                              const double w) const
  {
    return to_placed(
      original->get_intermediate_point(to_original(p1), to_original(p2), w));
  }

  template <int dim>
  dealii::Point<dim>
  PlacedManifold<dim>::get_new_point(
    const dealii::ArrayView<const dealii::Point<dim>> &points,
    const dealii::ArrayView<const double>             &weights) const
  {
    const auto moved = to_original(points);
    return to_placed(
      original->get_new_point(dealii::make_array_view(moved), weights));
  }

  template <int dim>
  void
  PlacedManifold<dim>::get_new_points(
    const dealii::ArrayView<const dealii::Point<dim>> &points,
    const dealii::Table<2, double>                    &weights,
    dealii::ArrayView<dealii::Point<dim>>              new_points) const
  {
    const auto moved = to_original(points);
    original->get_new_points(dealii::make_array_view(moved), weights, new_points);
    for (auto &p : new_points)
      p = to_placed(p);
  }

  template <int dim>
  dealii::Point<dim>
  PlacedManifold<dim>::project_to_manifold(
    const dealii::ArrayView<const dealii::Point<dim>> &points,
    const dealii::Point<dim>                          &candidate) const
  {
    const auto moved = to_original(points);
    return to_placed(original->project_to_manifold(dealii::make_array_view(moved),
                                                   to_original(candidate)));
  }

  template <int dim>
  dealii::Tensor<1, dim>
  PlacedManifold<dim>::get_tangent_vector(const dealii::Point<dim> &x1,
                                          const dealii::Point<dim> &x2) const
  {
    return rotation *
           original->get_tangent_vector(to_original(x1), to_original(x2));
  }

  template class PlacedManifold<2>;
  template class PlacedManifold<3>;
} // namespace vbe
