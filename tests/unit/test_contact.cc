// The contact barrier (issue 13): the scalar barrier and the assembled term
// against finite differences, near a plane and a sphere, on hexahedra and
// simplices; the largest feasible step is the exact time of impact; the
// measured distance and force are exact on a translated body; a start that
// a moving obstacle made infeasible is repaired.

#include <vbe/energy/contact_term.h>
#include <vbe/energy/elastic_term.h>
#include <vbe/energy/friction_term.h>
#include <vbe/energy/incremental_potential.h>
#include <vbe/fem/discretization.h>
#include <vbe/material/material_registry.h>

#include "box_scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace
{
  using namespace vbe;
  using Kind = ContactParameters::Obstacle::Kind;

  constexpr double d_hat = 0.15; // m: the box is 1 x 0.5 (x 0.4)
  constexpr double gap   = 0.02; // of the bottom face to the plane

  // A plane 'gap' below the box and a sphere 'gap' above a node of its
  // top, both within d_hat of some nodes.
  template <int dim>
  ContactParameters
  obstacles(const std::string &plane_offset = "-0.02")
  {
    ContactParameters c;
    ContactParameters::Obstacle plane;
    plane.kind = Kind::plane;
    plane.normal.assign(dim, 0.0);
    plane.normal[1]   = 1.0;
    plane.expressions = plane_offset;
    plane.moves       = plane_offset.find('t') != std::string::npos;
    ContactParameters::Obstacle sphere;
    sphere.kind        = Kind::sphere;
    sphere.radius      = 0.1;
    sphere.expressions = dim == 2 ? "1/3; 0.62" : "0.5; 0.62; 0.4"; // over a node
    c.obstacles        = {plane, sphere};
    c.barrier_distance  = d_hat;
    c.barrier_stiffness = 1e6;
    return c;
  }

  template <int dim>
  Scene
  free_box(const unsigned int degree, const bool simplex)
  {
    Scene s = vbe_test::neo_hookean_box(
      dim, degree,
      dim == 2 ? "3, 2 : 0, 0 : 1, 0.5 : true" :
                 "2, 1, 1 : 0, 0, 0 : 1, 0.5, 0.4 : true");
    s.boundary.clamped_ids   = {};
    s.mesh.simplex_generator = simplex;
    return s;
  }

  void
  fill_random(VectorType &v, std::mt19937 &rng, const double amplitude)
  {
    std::uniform_real_distribution<double> uniform(-amplitude, amplitude);
    for (const auto i : v.locally_owned_elements())
      v[i] = uniform(rng);
    v.compress(dealii::VectorOperation::insert);
  }

  // u = c along axis 1 at every dof of that component.
  template <int dim>
  void
  translate(const Discretization<dim> &disc, VectorType &u, const double c)
  {
    const unsigned int n = disc.fe.n_dofs_per_cell();
    std::vector<dealii::types::global_dof_index> indices(n);
    for (const auto &cell : disc.dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          cell->get_dof_indices(indices);
          for (unsigned int i = 0; i < n; ++i)
            if (disc.owned_dofs.is_element(indices[i]))
              u[indices[i]] = disc.dof_component[i] == 1 ? c : 0.0;
        }
    u.compress(dealii::VectorOperation::insert);
  }

  TEST(ContactBarrier, DerivativesMatchFiniteDifferences)
  {
    for (const double d : {1e-4 * d_hat, 0.01 * d_hat, 0.3 * d_hat, 0.9 * d_hat})
      {
        const double h = 1e-6 * d;
        const auto   b = log_barrier(d, d_hat);
        const auto   p = log_barrier(d + h, d_hat);
        const auto   m = log_barrier(d - h, d_hat);
        EXPECT_NEAR((p[0] - m[0]) / (2 * h), b[1], 1e-7 * std::abs(b[1])) << d;
        EXPECT_NEAR((p[1] - m[1]) / (2 * h), b[2], 1e-7 * std::abs(b[2])) << d;
        EXPECT_GT(b[0], 0.0);
        EXPECT_LT(b[1], 0.0); // repels
        EXPECT_GT(b[2], 0.0); // convex
      }
    // C2 at d_hat: value, slope and curvature vanish there.
    const auto near = log_barrier(d_hat * (1 - 1e-6), d_hat);
    EXPECT_LT(std::abs(near[0]), 1e-12 * d_hat * d_hat);
    EXPECT_LT(std::abs(near[1]), 1e-11 * d_hat);
    EXPECT_LT(std::abs(near[2]), 1e-5);
    EXPECT_EQ(log_barrier(2 * d_hat, d_hat)[0], 0.0);
  }

  template <int dim>
  struct Fixture
  {
    Fixture(const unsigned int degree, const bool simplex,
            const ContactParameters &contact_parameters, const bool elastic)
      : scene(free_box<dim>(degree, simplex))
      , disc(vbe::discretization_settings(scene), MPI_COMM_WORLD)
      , potential(disc)
      , contact(std::make_shared<ContactTerm<dim>>(disc, contact_parameters, 1e6))
    {
      if (elastic)
        {
          std::map<dealii::types::material_id, std::shared_ptr<const Material<dim>>>
            models;
          models[0] = create_material<dim>("neo_hookean",
                                           scene.materials[0].constants);
          potential.add_term(std::make_shared<ElasticTerm<dim>>(models));
        }
      potential.add_term(contact);
    }
    Scene                             scene;
    Discretization<dim>               disc;
    IncrementalPotential<dim>         potential;
    std::shared_ptr<ContactTerm<dim>> contact;
  };

  template <int dim>
  void
  check_derivatives(const unsigned int degree, const bool simplex)
  {
    Fixture<dim> f(degree, simplex, obstacles<dim>(), true);
    std::mt19937 rng(11);
    VectorType   u, d, g, g_plus, g_minus, Hd, work;
    for (VectorType *v : {&u, &d, &g, &g_plus, &g_minus, &Hd, &work})
      f.disc.reinit_vector(*v);
    MatrixType H;
    f.disc.reinit_matrix(H);
    fill_random(u, rng, 0.005); // nodes stay 0.015-0.025 from the plane
    fill_random(d, rng, 1.0);
    const PotentialValue at_u =
      f.potential.evaluate(u, EvaluationLevel::hessian, &g, &H);
    ASSERT_TRUE(at_u.feasible);
    ASSERT_GT(at_u.term_values[1], 0.0) << "no node within d_hat";

    const double h = 1e-7;
    work           = u;
    work.add(h, d);
    const double E_plus =
      f.potential.evaluate(work, EvaluationLevel::gradient, &g_plus).value;
    work = u;
    work.add(-h, d);
    const double E_minus =
      f.potential.evaluate(work, EvaluationLevel::gradient, &g_minus).value;
    const double directional = g * d;
    EXPECT_NEAR((E_plus - E_minus) / (2 * h), directional,
                1e-6 * std::abs(directional))
      << "dim " << dim << " degree " << degree << " simplex " << simplex;
    H.vmult(Hd, d);
    VectorType difference(g_plus);
    difference -= g_minus;
    difference /= 2 * h;
    difference -= Hd;
    EXPECT_LT(difference.l2_norm(), 1e-6 * Hd.l2_norm())
      << "dim " << dim << " degree " << degree << " simplex " << simplex;
  }

  TEST(ContactTerm, DerivativesMatchFiniteDifferences2D)
  {
    check_derivatives<2>(1, false);
    check_derivatives<2>(2, false);
    check_derivatives<2>(1, true);
  }

  TEST(ContactTerm, DerivativesMatchFiniteDifferences3D)
  {
    check_derivatives<3>(1, false);
    check_derivatives<3>(2, false);
    check_derivatives<3>(2, true);
  }

  // Friction lagged from a state near the plane, evaluated at states that
  // slip below and above the smoothing width: derivatives by finite
  // differences, and a positive semi-definite Hessian.
  template <int dim>
  void
  check_friction_derivatives(const unsigned int degree)
  {
    Fixture<dim> f(degree, false, obstacles<dim>(), false);
    auto friction = std::make_shared<FrictionTerm<dim>>(f.disc, f.contact, 0.4, 0.1);
    IncrementalPotential<dim> potential(f.disc);
    potential.add_term(friction);
    std::mt19937 rng(5);
    VectorType   u_n, u, d, g, g_plus, g_minus, Hd, work;
    for (VectorType *v : {&u_n, &u, &d, &g, &g_plus, &g_minus, &Hd, &work})
      f.disc.reinit_vector(*v);
    fill_random(u_n, rng, 0.005);
    friction->begin_step(u_n, 0.01); // eps = 1e-3 m
    for (const double slip : {3e-4, 1e-2}) // inside and beyond eps
      {
        fill_random(u, rng, slip);
        u += u_n;
        fill_random(d, rng, 1.0);
        MatrixType H;
        f.disc.reinit_matrix(H);
        const PotentialValue at_u =
          potential.evaluate(u, EvaluationLevel::hessian, &g, &H);
        ASSERT_GT(at_u.value, 0.0);
        const double h = 1e-8;
        work           = u;
        work.add(h, d);
        const double E_plus =
          potential.evaluate(work, EvaluationLevel::gradient, &g_plus).value;
        work = u;
        work.add(-h, d);
        const double E_minus =
          potential.evaluate(work, EvaluationLevel::gradient, &g_minus).value;
        EXPECT_NEAR((E_plus - E_minus) / (2 * h), g * d, 1e-6 * std::abs(g * d))
          << "dim " << dim << " slip " << slip;
        H.vmult(Hd, d);
        VectorType difference(g_plus);
        difference -= g_minus;
        difference /= 2 * h;
        difference -= Hd;
        // Beyond eps in 2D the Hessian vanishes (a single tangent
        // direction): then only the quotient's round-off, eps |g| / h ~
        // 1e-8 |g|, is left to bound.
        EXPECT_LT(difference.l2_norm(), 1e-5 * Hd.l2_norm() + 1e-6 * g.l2_norm())
          << "dim " << dim << " slip " << slip;
        EXPECT_GE(d * Hd, 0.0); // convex in x
      }
  }

  TEST(FrictionTerm, DerivativesMatchFiniteDifferences)
  {
    for (const double eps : {1e-3, 1.0})
      for (const double y : {0.1 * eps, 0.7 * eps, 3 * eps})
        {
          const double hh = 1e-7 * eps;
          const auto   f  = FrictionTerm<2>::smoothed_norm(y, eps);
          EXPECT_NEAR((FrictionTerm<2>::smoothed_norm(y + hh, eps)[0] -
                       FrictionTerm<2>::smoothed_norm(y - hh, eps)[0]) / (2 * hh),
                      f[1], 1e-7);
        }
    // C1 at eps, and |f0(y) - y| <= eps / 3.
    EXPECT_NEAR(FrictionTerm<2>::smoothed_norm(1 - 1e-12, 1)[0], 1.0, 1e-10);
    EXPECT_NEAR(FrictionTerm<2>::smoothed_norm(1 - 1e-12, 1)[1], 1.0, 1e-10);
    check_friction_derivatives<2>(1);
    check_friction_derivatives<2>(2);
    check_friction_derivatives<3>(1);
  }

  // The step to the first touch, exactly: just before it the state is
  // feasible, just after it is not.
  template <int dim>
  void
  check_time_of_impact(const bool simplex)
  {
    Fixture<dim> f(1, simplex, obstacles<dim>(), false);
    VectorType   u, dx, work;
    for (VectorType *v : {&u, &dx, &work})
      f.disc.reinit_vector(*v);
    for (const double direction : {-1.0, 1.0}) // to the plane, to the sphere
      {
        translate(f.disc, dx, direction * 0.01);
        const double s = f.potential.max_feasible_step(u, dx, 1e30);
        ASSERT_TRUE(std::isfinite(s));
        EXPECT_NEAR(s, gap / 0.01, 1e-12 * gap / 0.01);
        work = u;
        work.add(s * (1 - 1e-9), dx);
        EXPECT_TRUE(f.potential.evaluate(work, EvaluationLevel::value).feasible);
        work = u;
        work.add(s * (1 + 1e-9), dx);
        EXPECT_FALSE(f.potential.evaluate(work, EvaluationLevel::value).feasible);
      }
  }

  TEST(ContactTerm, FeasibleStepIsTheTimeOfImpact)
  {
    check_time_of_impact<2>(false);
    check_time_of_impact<3>(false);
    check_time_of_impact<3>(true);
  }

  // A translation by -c towards the plane (bottom face only, so that the
  // sphere is out of reach): distance gap - c at every bottom node, force
  // kappa * area * (-b'(gap - c)).
  template <int dim>
  void
  check_measure()
  {
    ContactParameters p = obstacles<dim>();
    p.obstacles.pop_back();
    p.boundary_ids = {2}; // y = 0
    Fixture<dim> f(2, false, p, false);
    VectorType   u;
    f.disc.reinit_vector(u);
    const double c = 0.012;
    translate(f.disc, u, -c);
    const ContactMeasure m    = f.contact->measure(u);
    const double         area = dim == 2 ? 1.0 : 0.4;
    EXPECT_NEAR(m.min_distance, gap - c, 1e-14);
    EXPECT_NEAR(m.force,
                -1e6 * area * log_barrier(gap - c, d_hat)[1],
                1e-10 * m.force);
    const PotentialValue e = f.potential.evaluate(u, EvaluationLevel::value);
    EXPECT_NEAR(e.value, 1e6 * area * log_barrier(gap - c, d_hat)[0],
                1e-10 * e.value);
  }

  TEST(ContactTerm, DistanceForceAndEnergyOfATranslation)
  {
    check_measure<2>();
    check_measure<3>();
  }

  // The plane rises 0.05 above the bottom face: make_admissible moves the
  // free nodes out to d_hat / 2, and the state is feasible again.
  TEST(ContactTerm, MovingObstacleStartIsRepaired)
  {
    Fixture<2> f(1, false, obstacles<2>("-0.02 + t"), false);
    f.contact->set_time(0.07);
    VectorType u;
    f.disc.reinit_vector(u);
    EXPECT_FALSE(f.potential.evaluate(u, EvaluationLevel::value).feasible);
    f.contact->make_admissible(u);
    EXPECT_TRUE(f.potential.evaluate(u, EvaluationLevel::value).feasible);
    EXPECT_NEAR(f.contact->measure(u).min_distance, 0.5 * d_hat, 1e-12);
  }
} // namespace
