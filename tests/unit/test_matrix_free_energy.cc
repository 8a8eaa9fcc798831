// E, its gradient and the feasible step by sum factorization against the
// FEValues cell pass (IncrementalPotential without use_matrix_free()).
//
// Both integrate the same terms at the same quadrature points; they differ
// in how F and the values are interpolated and in the order of the sums,
// so they agree to the round-off of those sums: E and each term to 1e-12
// of the summed absolute pieces (PotentialValue::magnitude), the gradient
// to 1e-12 of its largest entry (at a state far from equilibrium, where no
// entry is a cancellation), min J and the feasible step to 1e-12. A wrong
// JxW, a density or model from the other material, a missed constrained
// value (the iterate is nonzero on the clamped face here), a load or
// predictor not renewed after set_time/set_step is O(1).

#include <vbe/energy/dead_load_terms.h>
#include <vbe/energy/elastic_term.h>
#include <vbe/energy/gravity_term.h>
#include <vbe/energy/incremental_potential.h>
#include <vbe/energy/inertia_term.h>
#include <vbe/energy/matrix_free_energy.h>
#include <vbe/fem/discretization.h>
#include <vbe/material/material_registry.h>

#include "box_scene.h"

#include <gtest/gtest.h>

#include <cmath>

namespace
{
  using namespace vbe;

  /**
   * A 1 x 0.5 x 0.4 box with two materials (@p model for x < 0.5, the
   * Neo-Hookean beyond, rho 1000 and 250), inertia, gravity, a
   * time-dependent body force and a pressure on x = 1; the same terms in
   * an FEValues potential and a matrix-free one.
   */
  struct LoadedBox
  {
    LoadedBox(const unsigned int degree,
              const unsigned int cells,
              const std::string &model)
      : scene(vbe_test::neo_hookean_box(
          3, degree,
          std::to_string(2 * cells) + ", " + std::to_string(cells) + ", " +
            std::to_string(cells) + " : 0, 0, 0 : 1, 0.5, 0.4 : true"))
      , disc(vbe::discretization_settings(scene), MPI_COMM_WORLD)
      , assembled(disc)
      , matrix_free(disc)
    {
      for (const auto &cell : disc.triangulation.active_cell_iterators())
        cell->set_material_id(cell->center()[0] > 0.5 ? 1 : 0);
      const auto &constants = scene.materials[0].constants;
      std::map<dealii::types::material_id, std::shared_ptr<const Material<3>>>
        models{{0, create_material<3>(model, constants)},
               {1, create_material<3>("neo_hookean", constants)}};
      const std::map<dealii::types::material_id, double> densities{{0, 1000.0},
                                                                  {1, 250.0}};
      inertia = std::make_shared<InertiaTerm<3>>(disc, densities, false);
      body_force = std::make_shared<BodyForceTerm<3>>(
        disc, "100*(1+t)*y; -50*x*(1+2*t); 30*z", true);
      const std::vector<std::shared_ptr<const EnergyTerm<3>>> terms{
        std::make_shared<ElasticTerm<3>>(models), inertia,
        std::make_shared<GravityTerm<3>>(dealii::Tensor<1, 3>({0, 0, -9.81}),
                                         densities),
        body_force,
        std::make_shared<SurfaceLoadTerm<3>>(
          disc, SurfaceLoadTerm<3>::Kind::pressure,
          std::vector<dealii::types::boundary_id>{1}, "2e4*(1+y)", false)};
      for (const auto &term : terms)
        {
          assembled.add_term(term);
          matrix_free.add_term(term);
        }
      matrix_free.use_matrix_free();
      disc.reinit_vector(u);
      // Bending, shear and stretch, and 1 cm off the clamped face too.
      disc.interpolate("0.3*x*y + 0.1*x*x + 0.01; -0.25*x*x + 0.2*x*z; "
                       "0.15*x*y*z - 0.01",
                       u);
      VectorType chi;
      disc.reinit_vector(chi);
      disc.interpolate("0.2*x*y; -0.2*x*x; 0.1*x*z", chi);
      inertia->set_step(0.01, chi);
    }

    Scene                                 scene;
    Discretization<3>                     disc;
    IncrementalPotential<3>               assembled, matrix_free;
    std::shared_ptr<InertiaTerm<3>>       inertia;
    std::shared_ptr<BodyForceTerm<3>>     body_force;
    VectorType                            u;
  };

  /** Compares value, terms, magnitude, min J and gradient at @p u. */
  void
  expect_same_evaluation(LoadedBox &box, const VectorType &u,
                         const std::string &what)
  {
    VectorType g_assembled, g_matrix_free;
    box.disc.reinit_vector(g_assembled);
    box.disc.reinit_vector(g_matrix_free);
    const PotentialValue a =
      box.assembled.evaluate(u, EvaluationLevel::gradient, &g_assembled);
    const PotentialValue m =
      box.matrix_free.evaluate(u, EvaluationLevel::gradient, &g_matrix_free);
    ASSERT_TRUE(a.feasible) << what;
    ASSERT_TRUE(m.feasible) << what;
    const double scale = a.magnitude;
    EXPECT_GT(scale, 0.0);
    EXPECT_LE(std::abs(a.value - m.value), 1e-12 * scale) << what;
    EXPECT_LE(std::abs(a.magnitude - m.magnitude), 1e-12 * scale) << what;
    ASSERT_EQ(a.term_values.size(), m.term_values.size());
    for (unsigned int t = 0; t < a.term_values.size(); ++t)
      {
        EXPECT_NE(a.term_values[t], 0.0) << what << " term " << t;
        EXPECT_LE(std::abs(a.term_values[t] - m.term_values[t]), 1e-12 * scale)
          << what << " term " << t;
      }
    EXPECT_LE(std::abs(a.min_J - m.min_J), 1e-12) << what;
    EXPECT_GT(std::abs(a.min_J - 1.0), 0.01) << what; // deformed
    const double largest = g_assembled.linfty_norm();
    EXPECT_GT(largest, 0.0);
    VectorType difference = g_assembled;
    difference -= g_matrix_free;
    EXPECT_LE(difference.linfty_norm(), 1e-12 * largest) << what;
    // The value alone (the line search's call) is the same number.
    EXPECT_EQ(box.matrix_free.evaluate(u, EvaluationLevel::value).value,
              m.value)
      << what;
  }
} // namespace

TEST(MatrixFreeEnergy, ValueAndGradientAreTheCellPassForEveryMaterial)
{
  for (const auto &info : registered_materials())
    {
      LoadedBox box(2, 2, info.name);
      expect_same_evaluation(box, box.u, info.name);
    }
}

TEST(MatrixFreeEnergy, DegreesThreeAndFour)
{
  for (const unsigned int degree : {3u, 4u})
    {
      LoadedBox box(degree, 1, "stable_neo_hookean");
      expect_same_evaluation(box, box.u, "Q" + std::to_string(degree));
    }
}

TEST(MatrixFreeEnergy, FollowsNewLoadsAndPredictors)
{
  LoadedBox box(2, 2, "neo_hookean");
  expect_same_evaluation(box, box.u, "t = 0");
  box.body_force->set_time(0.7); // f(t) changes: the copy is remade
  VectorType chi;
  box.disc.reinit_vector(chi);
  box.disc.interpolate("-0.1*x; 0.3*x*y; 0.05*x*x", chi);
  box.inertia->set_step(0.02, chi); // a new chi and dt
  expect_same_evaluation(box, box.u, "t = 0.7");
}

TEST(MatrixFreeEnergy, InfeasibleWhereTheCellPassIs)
{
  LoadedBox box(2, 2, "neo_hookean");
  VectorType inverted;
  box.disc.reinit_vector(inverted);
  // u_x = -2 x: F_11 = -1, J < 0 everywhere.
  box.disc.interpolate("-2*x; 0; 0", inverted);
  const PotentialValue a =
    box.assembled.evaluate(inverted, EvaluationLevel::value);
  const PotentialValue m =
    box.matrix_free.evaluate(inverted, EvaluationLevel::value);
  EXPECT_FALSE(a.feasible);
  EXPECT_FALSE(m.feasible);
  EXPECT_TRUE(std::isinf(m.value));
}

TEST(MatrixFreeEnergy, FeasibleStepIsTheCellPass)
{
  LoadedBox  box(2, 2, "neo_hookean");
  VectorType dx;
  box.disc.reinit_vector(dx);
  // A compression that inverts the cells near x = 1 first.
  box.disc.interpolate("-1.5*x*x; 0.2*y; -0.3*x*z", dx);
  for (const double limit : {1.0, 10.0})
    {
      const double a = box.assembled.max_feasible_step(box.u, dx, limit);
      const double m = box.matrix_free.max_feasible_step(box.u, dx, limit);
      ASSERT_TRUE(std::isfinite(a)) << limit;
      EXPECT_LT(a, limit);
      EXPECT_LE(std::abs(a - m), 1e-12 * a) << limit;
    }
  // A step that inverts nothing within the limit: both infinite.
  dx *= 1e-3;
  EXPECT_TRUE(std::isinf(box.assembled.max_feasible_step(box.u, dx, 1.0)));
  EXPECT_TRUE(std::isinf(box.matrix_free.max_feasible_step(box.u, dx, 1.0)));
}

TEST(MatrixFreeEnergy, RefusesWhatItCannotEvaluate)
{
  LoadedBox               box(2, 1, "neo_hookean");
  IncrementalPotential<3> lumped(box.disc);
  lumped.add_term(std::make_shared<InertiaTerm<3>>(
    box.disc, std::map<dealii::types::material_id, double>{{0, 1.0}}, true));
  EXPECT_EQ(MatrixFreeEnergy<3>::unsupported_reason(box.disc, lumped.terms()),
            "the mass is lumped");
  EXPECT_THROW(lumped.use_matrix_free(), std::invalid_argument);
  EXPECT_EQ(MatrixFreeEnergy<3>::unsupported_reason(box.disc,
                                                    box.assembled.terms()),
            "");
}
