// The contact output (issue 27): the nodes' lumped areas sum to the area
// of the contact faces (the whole surface, or the bottom), exactly (the
// row sums of a face mass matrix sum to the face's area); a box held at a
// gap g above a plane, its bottom the contact surface, carries at every
// bottom node kappa w_i |b'(g)|, so its pressure is kappa |b'(g)| at every
// node (area and barrier weight agree, P2 simplices' even split too), its
// resultant is that pressure times the bottom's area, and the nodal field
// sums to the row.

#include <vbe/energy/contact_forces.h>
#include <vbe/energy/contact_term.h>
#include <vbe/fem/discretization.h>

#include "box_scene.h"

#include <gtest/gtest.h>

#include <cmath>

namespace
{
  using namespace vbe;

  // m: the box is 1 x 0.5 (x 0.4); no node but the bottom's is within
  // d_hat of the plane (the lowest others, of P2 simplices, at y = 0.0625)
  constexpr double d_hat = 0.05;
  constexpr double gap   = 0.02; // of the bottom face (y = 0) to the plane
  constexpr double kappa = 1e6;

  template <int dim>
  Scene
  box(const unsigned int degree, const bool simplex)
  {
    Scene s = vbe_test::neo_hookean_box(
      dim, degree,
      dim == 2 ? "3, 2 : 0, 0 : 1, 0.5 : true" :
                 "2, 1, 1 : 0, 0, 0 : 1, 0.5, 0.4 : true");
    s.boundary.clamped_ids   = {};
    s.mesh.simplex_generator = simplex;
    return s;
  }

  // The bottom (y = 0, colorized) as contact surface for hexahedra; the
  // simplex meshes do not keep the ids: their whole surface.
  template <int dim>
  ContactParameters
  floor_below(const bool simplex)
  {
    ContactParameters           c;
    ContactParameters::Obstacle plane;
    plane.kind = ContactParameters::Obstacle::Kind::plane;
    plane.normal.assign(dim, 0.0);
    plane.normal[1]     = 1.0;
    plane.expressions   = std::to_string(-gap);
    c.obstacles         = {plane};
    c.barrier_distance  = d_hat;
    c.barrier_stiffness = kappa;
    if (!simplex)
      c.boundary_ids = {2};
    return c;
  }

  // The sum of a nodal vector's entries (the plane's normal is y: the
  // barrier's x and z entries are 0); one rank.
  double
  sum_of_entries(const VectorType &v)
  {
    double sum = 0.0;
    for (const auto i : v.locally_owned_elements())
      sum += v[i];
    return sum;
  }

  template <int dim>
  void
  check(const unsigned int degree, const bool simplex)
  {
    const Scene         scene = box<dim>(degree, simplex);
    Discretization<dim> disc(vbe::discretization_settings(scene),
                             MPI_COMM_WORLD);
    const std::string   what = "dim " + std::to_string(dim) + " degree " +
                             std::to_string(degree) +
                             (simplex ? " simplex" : " hex");

    // dim entries per node, each the node's area
    const double surface = dim == 2 ? 3.0 : 2 * (0.5 + 0.4 + 0.2);
    const double bottom  = dim == 2 ? 1.0 : 0.4;
    EXPECT_NEAR(contact_node_areas(disc, {}).l1_norm() / dim, surface,
                1e-12 * surface)
      << what;
    if (!simplex)
      EXPECT_NEAR(contact_node_areas(disc, {2}).l1_norm() / dim, bottom,
                  1e-12 * bottom)
        << what;

    const ContactParameters parameters = floor_below<dim>(simplex);
    const VectorType        areas =
      contact_node_areas(disc, parameters.boundary_ids);
    ContactTerm<dim>        contact(disc, parameters, 1e6);
    ContactForces<dim> forces(disc, parameters.boundary_ids, &contact,
                              nullptr, nullptr, nullptr);
    VectorType         u;
    disc.reinit_vector(u);
    const auto state = forces.measure(u);
    ASSERT_EQ(state.resultants.size(), 1u);
    const auto  &row      = state.resultants[0];
    const double pressure = -kappa * log_barrier(gap, d_hat)[1];
    EXPECT_EQ(row.label, "obstacle 0");
    EXPECT_NEAR(row.max_pressure, pressure, 1e-12 * pressure) << what;
    // every node with a force carries the same pressure; the others none
    unsigned int with_force = 0;
    double       touching   = 0.0; // their area
    for (const auto i : state.pressure.locally_owned_elements())
      if (state.barrier[i] != 0.0) // one y entry per node
        {
          ++with_force;
          touching += areas[i];
          EXPECT_NEAR(state.pressure[i], pressure, 1e-12 * pressure) << what;
        }
    EXPECT_EQ(with_force, static_cast<unsigned int>(row.active)) << what;
    if (!simplex) // the bottom alone
      EXPECT_NEAR(touching, bottom, 1e-12 * bottom) << what;
    const double resultant = pressure * touching;
    EXPECT_NEAR(row.normal[1], resultant, 1e-12 * resultant) << what;
    EXPECT_NEAR(sum_of_entries(state.barrier), resultant, 1e-12 * resultant)
      << what;
  }

  TEST(ContactForces, AreasAndPressureOnAFlatGap2D)
  {
    check<2>(1, false);
    check<2>(2, false);
    check<2>(1, true);
    check<2>(2, true);
  }

  TEST(ContactForces, AreasAndPressureOnAFlatGap3D)
  {
    check<3>(1, false);
    check<3>(2, false);
    check<3>(1, true);
    check<3>(2, true);
  }
} // namespace
