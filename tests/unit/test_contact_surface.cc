// The contact surface of issue 24: the boundary faces as linear
// primitives through their support points. On boxes of hexahedra and
// tetrahedra (degree 1 and 2) and rectangles, the surface is closed
// (every edge on exactly two triangles, every vertex on two segments),
// has the Euler characteristic of a sphere (of a circle in 2D), its area
// (perimeter) is the box's, every vertex lies on the box's boundary with
// dofs that are its own, and it is the same on any number of ranks
// (unit_contact_surface_np2 runs these on two).

#include <vbe/experiment/scene.h>
#include <vbe/fem/contact_surface.h>
#include <vbe/fem/discretization.h>

#include <deal.II/base/mpi.h>

#include "box_scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

namespace
{
  using namespace vbe;

  // The box of every case: 1 x 0.5 (x 0.4), faces colourized 0 .. 2 dim - 1.
  template <int dim>
  Scene
  box(const unsigned int degree, const bool simplex)
  {
    Scene s = vbe_test::neo_hookean_box(
      dim, degree,
      dim == 2 ? "3, 2 : 0, 0 : 1, 0.5 : true" :
                 "2, 1, 1 : 0, 0, 0 : 1, 0.5, 0.4 : true");
    s.mesh.simplex_generator = simplex;
    return s;
  }

  template <int dim>
  bool
  on_box_boundary(const dealii::Point<dim> &X)
  {
    const double upper[3] = {1.0, 0.5, 0.4};
    for (unsigned int d = 0; d < dim; ++d)
      if (std::abs(X[d]) < 1e-12 || std::abs(X[d] - upper[d]) < 1e-12)
        return true;
    return false;
  }

  double
  triangle_area(const dealii::Point<3> &a,
                const dealii::Point<3> &b,
                const dealii::Point<3> &c)
  {
    return 0.5 * dealii::cross_product_3d(b - a, c - a).norm();
  }

  void
  check_box_3d(const unsigned int degree, const bool simplex)
  {
    const Scene          scene = box<3>(degree, simplex);
    const Discretization<3> disc(discretization_settings(scene), MPI_COMM_WORLD);
    const auto s = extract_contact_surface(disc, {});

    double area = 0.0;
    std::map<std::array<unsigned int, 2>, unsigned int> uses;
    for (const auto &t : s.faces)
      {
        area += triangle_area(s.vertices[t[0]].X, s.vertices[t[1]].X,
                              s.vertices[t[2]].X);
        for (unsigned int a = 0; a < 3; ++a)
          ++uses[{std::min(t[a], t[(a + 1) % 3]), std::max(t[a], t[(a + 1) % 3])}];
      }
    EXPECT_NEAR(area, 2 * (0.5 + 0.4 * 0.5 + 0.4), 1e-12);
    EXPECT_EQ(uses.size(), s.edges.size());
    for (const auto &[edge, n] : uses)
      EXPECT_EQ(n, 2u) << "edge " << edge[0] << "-" << edge[1];
    // A closed surface of genus 0.
    EXPECT_EQ(long(s.vertices.size()) - long(s.edges.size()) +
                long(s.faces.size()),
              2);
    EXPECT_EQ(s.n_components, 1u);

    // Every vertex on the boundary, with dim dofs of its own.
    std::set<dealii::types::global_dof_index> seen;
    for (const auto &v : s.vertices)
      {
        EXPECT_TRUE(on_box_boundary<3>(v.X)) << v.X;
        for (unsigned int d = 0; d < 3; ++d)
          EXPECT_TRUE(seen.insert(v.dofs[d]).second);
      }
    // 2 k^2 triangles per quadrilateral boundary face, k^2 per triangle,
    // counted over the mesh's boundary faces on every rank.
    unsigned int pieces = 0;
    for (const auto &cell : disc.triangulation.active_cell_iterators())
      if (cell->is_locally_owned())
        for (const auto f : cell->face_indices())
          if (cell->face(f)->at_boundary())
            pieces += (simplex ? 1 : 2) * degree * degree;
    EXPECT_EQ(s.faces.size(),
              dealii::Utilities::MPI::sum(pieces, MPI_COMM_WORLD));
  }

  TEST(ContactSurface, HexahedraQ1)
  {
    check_box_3d(1, false);
  }

  TEST(ContactSurface, HexahedraQ2)
  {
    check_box_3d(2, false);
  }

  TEST(ContactSurface, TetrahedraP1)
  {
    check_box_3d(1, true);
  }

  TEST(ContactSurface, TetrahedraP2)
  {
    check_box_3d(2, true);
  }

  TEST(ContactSurface, Rectangle2D)
  {
    for (const unsigned int degree : {1u, 2u})
      {
        const Scene          scene = box<2>(degree, false);
        const Discretization<2> disc(discretization_settings(scene),
                                     MPI_COMM_WORLD);
        const auto s = extract_contact_surface(disc, {});
        double     perimeter = 0.0;
        std::vector<unsigned int> uses(s.vertices.size());
        for (const auto &e : s.faces)
          {
            perimeter += (s.vertices[e[0]].X - s.vertices[e[1]].X).norm();
            ++uses[e[0]];
            ++uses[e[1]];
          }
        EXPECT_NEAR(perimeter, 3.0, 1e-12);
        for (const unsigned int n : uses)
          EXPECT_EQ(n, 2u);
        EXPECT_EQ(s.faces.size(), degree * 2 * (3 + 2));
        EXPECT_EQ(s.vertices.size(), s.faces.size());
        EXPECT_EQ(s.n_components, 1u);
      }
  }

  // Only the faces with the selected ids: the clamped end x = 0 (id 0) of
  // the Q2 box, 1 x 1 quadrilateral of 8 triangles, an open surface whose
  // border has 8 edges on one triangle each.
  TEST(ContactSurface, SelectedBoundaryIds)
  {
    const Scene          scene = box<3>(2, false);
    const Discretization<3> disc(discretization_settings(scene), MPI_COMM_WORLD);
    const auto s = extract_contact_surface(disc, {0});
    EXPECT_EQ(s.faces.size(), 8u);
    EXPECT_EQ(s.vertices.size(), 9u);
    for (const auto &v : s.vertices)
      EXPECT_NEAR(v.X[0], 0.0, 1e-14);
    EXPECT_EQ(s.edges.size(), 16u);
  }
} // namespace
