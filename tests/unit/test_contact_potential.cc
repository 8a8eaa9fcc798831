// The surface contact term inside the incremental potential (issue 24),
// on the squashed box of squashed_box.h, two cells high, so that its top
// and bottom faces share no cell (self contact), with its elastic
// energy: the potential's gradient and Hessian against central
// differences; a Hessian whose pattern lacks the contact couplings is
// widened once and not again; and the linear solvers that kept a
// factorization or hierarchy of the narrower matrix start over (the
// widened matrix sits at the same address), so their solution equals a
// fresh solver's. The contact value is added once, not once per rank
// (unit_contact_surface_np2 runs these on 2 ranks).

#include <vbe/energy/elastic_term.h>
#include <vbe/energy/incremental_potential.h>
#include <vbe/energy/surface_contact_term.h>
#include <vbe/material/material_registry.h>
#include <vbe/solvers/linear/linear_solver.h>

#include "squashed_box.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace
{
  using namespace vbe;
  using Squashed = vbe_test::SquashedBox;

  struct ContactPotential
  {
    ContactPotential()
      : s(2)
      , potential(s.disc)
      , elastic_only(s.disc)
    {
      std::map<dealii::types::material_id, std::shared_ptr<const Material<3>>>
        models{{0, create_material<3>("neo_hookean",
                                      s.scene.materials[0].constants)}};
      const auto elastic = std::make_shared<ElasticTerm<3>>(models);
      contact = std::make_shared<SurfaceContactTerm<3>>(s.disc, s.parameters,
                                                        1e6, true);
      potential.add_term(elastic);
      potential.add_global_term(contact);
      elastic_only.add_term(elastic);
    }

    Squashed                               s;
    IncrementalPotential<3>                potential, elastic_only;
    std::shared_ptr<SurfaceContactTerm<3>> contact;
  };

  TEST(ContactPotential, ValueIsElasticPlusContactOnce)
  {
    ContactPotential f;
    const auto       all = f.potential.evaluate(f.s.u, EvaluationLevel::value);
    const double     elastic = f.elastic_only.value(f.s.u);
    const double     barrier =
      f.contact
        ->evaluate(f.s.u, EvaluationLevel::value, HessianProjection::none)
        .value;
    ASSERT_TRUE(all.feasible);
    ASSERT_GT(barrier, 0.0);
    EXPECT_NEAR(all.value, elastic + barrier, 1e-12 * std::abs(all.value));
    ASSERT_EQ(all.term_values.size(), 2u);
    EXPECT_DOUBLE_EQ(all.term_values[1], barrier);
  }

  TEST(ContactPotential, DerivativesAndPatternWidening)
  {
    ContactPotential f;
    VectorType       g;
    MatrixType       H;
    f.s.disc.reinit_vector(g);
    f.s.disc.reinit_matrix(H); // the cells' couplings only
    const auto e = f.potential.evaluate(f.s.u, EvaluationLevel::hessian, &g, &H);
    ASSERT_TRUE(e.feasible);
    EXPECT_EQ(f.potential.pattern_rebuilds(), 1u);
    f.potential.evaluate(f.s.u, EvaluationLevel::hessian, &g, &H);
    EXPECT_EQ(f.potential.pattern_rebuilds(), 1u); // it holds now

    vbe_test::expect_derivatives_match(
      f.s, g, H,
      [&](const VectorType &x, VectorType &gradient) {
        return f.potential.evaluate(x, EvaluationLevel::gradient, &gradient)
          .value;
      },
      3, 4, 1e-10);
  }

  // Projected pair blocks: H w . w >= the elastic part's for every w.
  TEST(ContactPotential, ProjectedBlocksAddNoNegativeCurvature)
  {
    ContactPotential f;
    const auto       c = f.contact->evaluate(f.s.u, EvaluationLevel::hessian,
                                       HessianProjection::element);
    ASSERT_FALSE(c.hessian.empty());
    std::mt19937                           rng(5);
    std::normal_distribution<double>       normal;
    for (const auto &block : c.hessian)
      for (int k = 0; k < 3; ++k)
        {
          dealii::Vector<double> w(block.values.m()), Hw(block.values.m());
          for (auto &x : w)
            x = normal(rng);
          block.values.vmult(Hw, w);
          EXPECT_GE(Hw * w, -1e-10 * block.values.frobenius_norm() * (w * w));
        }
  }

  // The narrow matrix is set up first; the widened one at the same
  // address must not reuse its factorization or hierarchy.
  void
  solvers_start_over(const std::string &solver, const std::string &preconditioner)
  {
    ContactPotential f;
    VectorType       g, x, reference;
    MatrixType       H;
    f.s.disc.reinit_vector(g);
    f.s.disc.reinit_vector(x);
    f.s.disc.reinit_vector(reference);
    f.s.disc.reinit_matrix(H);
    LinearSolverParameters parameters;
    parameters.solver             = solver;
    parameters.preconditioner     = preconditioner;
    parameters.relative_tolerance = 1e-12;
    LinearSolver kept(parameters, {f.s.disc.rigid_body_modes()},
                  SymmetricMatrixKind::positive_definite);
    f.elastic_only.evaluate(f.s.u, EvaluationLevel::hessian, &g, &H,
                            HessianProjection::quadrature_point);
    ASSERT_TRUE(kept.setup(H).success);
    f.potential.evaluate(f.s.u, EvaluationLevel::hessian, &g, &H,
                         HessianProjection::quadrature_point);
    ASSERT_EQ(f.potential.pattern_rebuilds(), 1u);
    ASSERT_TRUE(kept.setup(H).success);
    ASSERT_TRUE(kept.solve(x, g).success);
    LinearSolver fresh(parameters, {f.s.disc.rigid_body_modes()},
                       SymmetricMatrixKind::positive_definite);
    ASSERT_TRUE(fresh.setup(H).success);
    ASSERT_TRUE(fresh.solve(reference, g).success);
    VectorType difference(x);
    difference -= reference;
    EXPECT_LT(difference.l2_norm(), 1e-8 * reference.l2_norm()) << solver;
  }

  TEST(ContactPotential, KluStartsOverOnAWiderPattern)
  {
    solvers_start_over("klu", "amg");
  }

  TEST(ContactPotential, MumpsStartsOverOnAWiderPattern)
  {
    solvers_start_over("mumps", "amg");
  }

  TEST(ContactPotential, AmgStartsOverOnAWiderPattern)
  {
    solvers_start_over("cg", "amg");
  }
} // namespace
