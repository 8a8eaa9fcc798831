// The initial-state check of contact between bodies: two boxes (1 x 0.5 x
// 0.4; 2D 1 x 0.5) whose copy is shifted so that they overlap, are
// apart, or touch face to face; the edge that passes through a face is
// found exactly when CGAL's independent test finds an intersection (3D),
// and for 2D by the shift's geometry.

#include <vbe/energy/surface_crossing.h>

#include "cgal_surface_check.h"
#include "two_box_surfaces.h"

#include <gtest/gtest.h>

namespace
{
  using namespace vbe;

  template <int dim>
  std::vector<dealii::Point<dim>>
  reference_positions(const ContactSurface<dim> &s)
  {
    std::vector<dealii::Point<dim>> x;
    for (const auto &v : s.vertices)
      x.push_back(v.X);
    return x;
  }

  TEST(SurfaceCrossing, OverlappingBoxesCrossApartOnesDoNot)
  {
    // Shifts along x, y, z and diagonally; overlap where every |shift_d|
    // is below the box's extent in d.
    const std::vector<dealii::Tensor<1, 3>> shifts = {
      dealii::Tensor<1, 3>({0.5, 0.1, 0.05}), dealii::Tensor<1, 3>({0.9, 0.4, 0.3}),
      dealii::Tensor<1, 3>({1.2, 0.0, 0.0}), dealii::Tensor<1, 3>({0.3, 0.6, 0.0}),
      dealii::Tensor<1, 3>({0.2, 0.2, 0.45}), dealii::Tensor<1, 3>({0.33, 0.21, 0.17})};
    for (const auto &shift : shifts)
      {
        const auto s       = vbe_test::two_box_surfaces<3>(shift);
        const auto x       = reference_positions(s);
        const bool overlap = std::abs(shift[0]) < 1 && std::abs(shift[1]) < 0.5 &&
                             std::abs(shift[2]) < 0.4;
        EXPECT_EQ(find_surface_crossing(s, x, false).has_value(), overlap)
          << shift;
        EXPECT_EQ(vbe_test::surface_self_intersects(s, x), overlap) << shift;
      }
  }

  TEST(SurfaceCrossing, TwoDimensions)
  {
    for (const auto &[shift, overlap] :
         std::vector<std::pair<dealii::Tensor<1, 2>, bool>>{
           {dealii::Tensor<1, 2>({0.5, 0.2}), true},
           {dealii::Tensor<1, 2>({0.95, 0.45}), true},
           {dealii::Tensor<1, 2>({1.1, 0.2}), false},
           {dealii::Tensor<1, 2>({0.2, 0.7}), false}})
      {
        const auto s = vbe_test::two_box_surfaces<2>(shift);
        EXPECT_EQ(find_surface_crossing(s, reference_positions(s), false)
                    .has_value(),
                  overlap)
          << shift;
      }
  }

  TEST(SurfaceCrossing, OneBodyDoesNotCrossItself)
  {
    const auto s = vbe_test::two_box_surfaces<3>(dealii::Tensor<1, 3>({5, 0, 0}));
    EXPECT_FALSE(find_surface_crossing(s, reference_positions(s), true));
  }
} // namespace
