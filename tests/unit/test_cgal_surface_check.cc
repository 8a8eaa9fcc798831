// The CGAL oracle of the contact tests (tests/support/cgal_surface_check.h)
// on cases whose answer is known: two boxes' surfaces apart, touching
// faces moved through each other, one vertex pushed through the other
// box's face, and a box folded onto itself.

#include <vbe/experiment/scene.h>
#include <vbe/fem/contact_surface.h>

#include "box_scene.h"
#include "cgal_surface_check.h"

#include <gtest/gtest.h>

namespace
{
  using namespace vbe;

  // The Q1 box surface 1 x 0.5 x 0.4 and its copy shifted along z by
  // 0.4 + gap, as one surface.
  ContactSurface<3>
  two_boxes(const double gap)
  {
    const Scene s = vbe_test::neo_hookean_box(
      3, 1, "2, 1, 1 : 0, 0, 0 : 1, 0.5, 0.4 : true");
    const Discretization<3> disc(discretization_settings(s), MPI_COMM_WORLD);
    ContactSurface<3>       one  = extract_contact_surface(disc, {});
    ContactSurface<3>       both = one;
    const auto              n    = static_cast<unsigned int>(one.vertices.size());
    for (auto v : one.vertices)
      {
        v.X[2] += 0.4 + gap;
        both.vertices.push_back(v);
      }
    for (auto f : one.faces)
      both.faces.push_back({f[0] + n, f[1] + n, f[2] + n});
    return both;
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
