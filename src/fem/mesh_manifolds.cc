#include <vbe/fem/mesh_manifolds.h>

#include <deal.II/grid/manifold.h>
#include <deal.II/grid/manifold_lib.h>

namespace vbe
{
  template <int dim>
  void
  bind_manifolds_to(dealii::Triangulation<dim> &triangulation)
  {
    for (const auto id : triangulation.get_manifold_ids())
      {
        if (id == dealii::numbers::flat_manifold_id)
          continue;
        const auto *transfinite =
          dynamic_cast<const dealii::TransfiniteInterpolationManifold<dim> *>(
            &triangulation.get_manifold(id));
        if (transfinite == nullptr)
          continue; // the other manifolds hold no triangulation
        // The stale manifold must be gone before the new one looks at the
        // cells: initialize() asks the faces' manifolds for points, and the
        // faces inside the region carry this very id.
        triangulation.set_manifold(id, dealii::FlatManifold<dim>());
        dealii::TransfiniteInterpolationManifold<dim> own;
        own.initialize(triangulation);
        triangulation.set_manifold(id, own);
      }
  }

  template <int dim>
  bool
  has_curved_manifolds(const dealii::Triangulation<dim> &triangulation)
  {
    for (const auto id : triangulation.get_manifold_ids())
      if (id != dealii::numbers::flat_manifold_id &&
          dynamic_cast<const dealii::FlatManifold<dim> *>(
            &triangulation.get_manifold(id)) == nullptr)
        return true;
    return false;
  }

  template void
  bind_manifolds_to<2>(dealii::Triangulation<2> &);
  template void
  bind_manifolds_to<3>(dealii::Triangulation<3> &);
  template bool
  has_curved_manifolds<2>(const dealii::Triangulation<2> &);
  template bool
  has_curved_manifolds<3>(const dealii::Triangulation<3> &);
} // namespace vbe
