// The memory guard's estimate of contact between surfaces: every rank
// holds the whole surface, 3 kB per surface vertex, which the estimate
// adds per rank (not divided by the ranks) and only with that contact.

#include <vbe/fem/memory_estimate.h>

#include <gtest/gtest.h>

namespace
{
  vbe::DiscretizationSettings
  settings(const unsigned int dim, const unsigned int degree,
           const unsigned int refinements, const bool contact)
  {
    vbe::DiscretizationSettings s;
    s.dimension                      = dim;
    s.discretization.fe_degree       = degree;
    s.mesh.global_refinements        = refinements;
    s.replicated_contact_surface     = contact;
    return s;
  }

  double
  surface_bytes(const vbe::DiscretizationSettings &s, const double faces,
                const bool simplex, const unsigned int ranks)
  {
    auto without = s;
    without.replicated_contact_surface = false;
    return vbe::estimate_memory(s, 7, faces, simplex, ranks).bytes -
           vbe::estimate_memory(without, 7, faces, simplex, ranks).bytes;
  }
} // namespace

TEST(MemoryEstimate, ContactSurfaceIsCountedOnEveryRank)
{
  // 24 coarse quadrilateral faces (two hyper_balls), 2 refinements: 384
  // faces, Q2: 4 nodes each.
  const auto q2 = settings(3, 2, 2, true);
  EXPECT_DOUBLE_EQ(surface_bytes(q2, 24, false, 1), 3e3 * 24 * 16 * 4);
  EXPECT_DOUBLE_EQ(surface_bytes(q2, 24, false, 3), 3e3 * 24 * 16 * 4);
  // P1 triangles: half a vertex a face; 2D Q1 segments: 2^r of them.
  EXPECT_DOUBLE_EQ(surface_bytes(settings(3, 1, 1, true), 10, true, 2),
                   3e3 * 10 * 4 * 0.5);
  EXPECT_DOUBLE_EQ(surface_bytes(settings(2, 1, 3, true), 8, false, 1),
                   3e3 * 8 * 8);
  // Without contact between surfaces the boundary faces count nothing.
  const auto none = settings(3, 2, 2, false);
  EXPECT_DOUBLE_EQ(vbe::estimate_memory(none, 7, 24, false, 1).bytes,
                   vbe::estimate_memory(none, 7, 1e9, false, 1).bytes);
}
