// The p-multigrid's coarse level and its preconditioner.
//
// Galerkin identity: P interpolates Q1 into Q2, so for Q1 dofs off the
// Dirichlet boundary (P^T H_2 P)_jk = a(phi_j, phi_k), the Q1 Hessian. At
// rest on an affine mesh the Neo-Hookean tangent is the constant linear
// elasticity tensor and the integrands of both the stiffness and the mass
// are polynomials that QGauss(2) (Q1) and QGauss(3) (Q2) integrate
// exactly, so the identity holds to round-off. A wrong weight, a missed
// or doubled entry, or a boundary dof leaking into the coarse space
// breaks it by O(1). On the boundary the coarse matrix must keep only a
// positive diagonal. The same holds for P2 -> P1 on tetrahedra (QGaussSimplex
// of the same exactness).
//
// Preconditioner: a two-level method with a fixed smoother has CG
// iteration counts independent of h. Doubling the cells per direction
// (8x the dofs) may add at most 30% + 1 iterations (the flatness
// bound), and the solution must match MUMPS to the CG tolerance times the
// condition number (1e-10 relative residual, 1e-6 relative error).

#include <vbe/energy/elastic_term.h>
#include <vbe/energy/incremental_potential.h>
#include <vbe/energy/inertia_term.h>
#include <vbe/fem/discretization.h>
#include <vbe/fem/linear_coarse_level.h>
#include <vbe/material/material_registry.h>
#include <vbe/solvers/linear/linear_solver.h>

#include "box_scene.h"

#include <gtest/gtest.h>

#include <cmath>

namespace
{
  using namespace vbe;

  Scene
  box_scene(const unsigned int degree,
            const unsigned int cells,
            const bool         simplex)
  {
    const std::string n = std::to_string(cells);
    Scene s = vbe_test::neo_hookean_box(3, degree,
                                        std::to_string(2 * cells) + ", " + n +
                                          ", " + n + " : 0, 0, 0 : 1, 0.5, 0.4 : true");
    s.mesh.simplex_generator = simplex;
    return s;
  }

  /** Elastic + inertia Hessian of a box clamped at x = 0, at rest. */
  struct BoxHessian
  {
    BoxHessian(const unsigned int degree,
               const unsigned int cells,
               const bool         simplex = false)
      : scene(box_scene(degree, cells, simplex))
      , disc(vbe::discretization_settings(scene), MPI_COMM_WORLD)
      , potential(disc)
    {
      std::map<dealii::types::material_id, std::shared_ptr<const Material<3>>>
        models;
      models[0] = create_material<3>("neo_hookean", scene.materials[0].constants);
      auto inertia = std::make_shared<InertiaTerm<3>>(
        disc, std::map<dealii::types::material_id, double>{{0, 1000.0}}, false);
      VectorType u, g;
      disc.reinit_vector(u);
      disc.reinit_vector(g);
      inertia->set_step(0.01, u);
      potential.add_term(std::make_shared<ElasticTerm<3>>(models));
      potential.add_term(inertia);
      disc.reinit_matrix(hessian);
      potential.evaluate(u, EvaluationLevel::hessian, &g, &hessian);
    }

    Scene                   scene;
    Discretization<3>       disc;
    IncrementalPotential<3> potential;
    MatrixType              hessian;
  };

} // namespace

namespace
{
  void
  check_galerkin_operator(const bool simplex)
  {
  BoxHessian fine(2, 2, simplex), linear(1, 2, simplex);
  const auto level = make_linear_coarse_level(fine.disc);
  ASSERT_TRUE(level->owned_dofs == linear.disc.owned_dofs);

  MatrixType HP, coarse;
  fine.hessian.mmult(HP, level->prolongation);
  level->prolongation.Tmmult(coarse, HP);

  const auto &constraints = linear.disc.homogeneous_constraints;
  double      max_entry = 0, max_difference = 0;
  for (const auto j : level->owned_dofs)
    {
      max_entry = std::max(max_entry, std::abs(linear.hessian.el(j, j)));
      if (constraints.is_constrained(j))
        {
          // Decoupled, with the fine level's positive diagonal.
          EXPECT_GT(coarse.el(j, j), 0.0) << j;
          for (auto e = coarse.begin(j); e != coarse.end(j); ++e)
            if (e->column() != j)
              EXPECT_EQ(e->value(), 0.0) << j << " " << e->column();
          continue;
        }
      for (auto e = linear.hessian.begin(j); e != linear.hessian.end(j); ++e)
        if (!constraints.is_constrained(e->column()))
          max_difference = std::max(max_difference,
                                    std::abs(e->value() - coarse.el(j, e->column())));
      for (auto e = coarse.begin(j); e != coarse.end(j); ++e)
        if (constraints.is_constrained(e->column()))
          EXPECT_EQ(e->value(), 0.0) << j << " " << e->column();
        else
          max_difference =
            std::max(max_difference,
                     std::abs(e->value() - linear.hessian.el(j, e->column())));
    }
  max_entry      = dealii::Utilities::MPI::max(max_entry, MPI_COMM_WORLD);
  max_difference = dealii::Utilities::MPI::max(max_difference, MPI_COMM_WORLD);
  EXPECT_LT(max_difference, 1e-12 * max_entry);
  }
} // namespace

TEST(PMultigrid, GalerkinOperatorIsTheQ1Hessian)
{
  check_galerkin_operator(false);
}

TEST(PMultigrid, GalerkinOperatorIsTheP1HessianOnTetrahedra)
{
  check_galerkin_operator(true);
}

namespace
{
  /** CG iterations of pmg on the box with @p cells, checked against MUMPS. */
  unsigned int
  pmg_iterations(const unsigned int cells)
  {
    BoxHessian box(2, cells);
    VectorType b, x, x_direct, r;
    for (VectorType *v : {&b, &x, &x_direct, &r})
      box.disc.reinit_vector(*v);
    for (const auto i : b.locally_owned_elements())
      b[i] = std::sin(1.0 + i);
    b.compress(dealii::VectorOperation::insert);
    box.disc.homogeneous_constraints.set_zero(b);

    LinearSolverParameters parameters;
    parameters.solver             = "cg";
    parameters.preconditioner     = "pmg";
    parameters.relative_tolerance = 1e-10;
    MultigridData multigrid{box.disc.rigid_body_modes(),
                            make_linear_coarse_level(box.disc)};
    LinearSolver pmg(parameters, multigrid);
    EXPECT_TRUE(pmg.setup(box.hessian).success);
    const LinearSolveReport solved = pmg.solve(x, b);
    EXPECT_TRUE(solved.success) << solved.message;

    parameters.solver = "mumps";
    LinearSolver direct(parameters);
    EXPECT_TRUE(direct.setup(box.hessian).success);
    EXPECT_TRUE(direct.solve(x_direct, b).success);
    box.hessian.vmult(r, x);
    r -= b;
    EXPECT_LE(r.l2_norm(), 1.01e-10 * b.l2_norm());
    r = x;
    r -= x_direct;
    EXPECT_LE(r.l2_norm(), 1e-6 * x_direct.l2_norm());
    return solved.iterations;
  }
} // namespace

TEST(PMultigrid, IterationsIndependentOfTheMesh)
{
  const unsigned int coarse = pmg_iterations(2);
  const unsigned int fine   = pmg_iterations(4);
  EXPECT_LE(fine, 1.3 * coarse + 1) << coarse << " -> " << fine;
  EXPECT_LE(coarse, 30u);
}
