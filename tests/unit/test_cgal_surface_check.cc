// The CGAL oracle of the contact tests (tests/support/cgal_surface_check.h)
// on cases whose answer is known: two boxes' surfaces apart, touching
// faces moved through each other, one vertex pushed through the other
// box's face, and a box folded onto itself.

#include <vbe/experiment/scene.h>
#include <vbe/fem/contact_surface.h>

#include "cgal_surface_check.h"
#include "two_box_surfaces.h"

#include <gtest/gtest.h>

namespace
{
  using namespace vbe;

  // The upper box 0.4 + gap above the lower one's bottom: gap between them.
  ContactSurface<3>
  two_boxes(const double gap)
  {
    return vbe_test::two_box_surfaces<3>(dealii::Tensor<1, 3>({0, 0, 0.4 + gap}));
  }

  std::vector<dealii::Point<3>>
  positions(const ContactSurface<3> &s)
  {
    std::vector<dealii::Point<3>> x;
    for (const auto &v : s.vertices)
      x.push_back(v.X);
    return x;
  }

  TEST(CgalSurfaceCheck, KnownAnswers)
  {
    const auto apart = two_boxes(1e-3);
    EXPECT_FALSE(vbe_test::surface_self_intersects(apart, positions(apart)));

    const auto overlap = two_boxes(-1e-3);
    EXPECT_TRUE(vbe_test::surface_self_intersects(overlap, positions(overlap)));

    // One vertex of the upper box's bottom pushed 2e-3 down, through the
    // lower box's top, 1e-3 below.
    auto x = positions(apart);
    const auto n = apart.vertices.size() / 2;
    for (std::size_t v = n; v < x.size(); ++v)
      if (std::abs(x[v][2] - 0.401) < 1e-12 && std::abs(x[v][0] - 0.5) < 1e-12)
        {
          x[v][2] -= 2e-3;
          break;
        }
    EXPECT_TRUE(vbe_test::surface_self_intersects(apart, x));

    // One box alone, its top pushed down through its bottom: folded.
    ContactSurface<3> single = apart;
    single.vertices.resize(n);
    single.faces.resize(apart.faces.size() / 2);
    auto y = positions(single);
    EXPECT_FALSE(vbe_test::surface_self_intersects(single, y));
    for (auto &p : y)
      if (std::abs(p[2] - 0.4) < 1e-12 && p[0] > 0.25 && p[0] < 0.75)
        p[2] = -0.1;
    EXPECT_TRUE(vbe_test::surface_self_intersects(single, y));
  }
} // namespace
