// MinimumCertifier against an independent oracle: LAPACK's dense
// generalized eigenvalues of the same assembled pencil (H, M). A slender
// Neo-Hookean column (clamped at x = 0) compressed uniformly along its
// axis far beyond Euler's critical strain (pi^2 h^2 / (48 L^2) = 1.3e-3)
// has an indefinite Hessian; the reference state a positive definite one.

#include <vbe/energy/elastic_term.h>
#include <vbe/energy/incremental_potential.h>
#include <vbe/energy/inertia_term.h>
#include <vbe/fem/discretization.h>
#include <vbe/material/material_registry.h>
#include <vbe/solvers/nonlinear/minimum_certifier.h>

#include <deal.II/base/point.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/lac/lapack_full_matrix.h>

#include "../support/box_scene.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>

namespace
{
  using namespace vbe;

  struct CompressedColumn
  {
    explicit CompressedColumn(const double strain)
      : scene(vbe_test::neo_hookean_box(
          3, 1, "12, 2, 2 : 0, 0, 0 : 1, 0.08, 0.08 : true"))
      , disc(discretization_settings(scene), MPI_COMM_WORLD)
      , potential(disc)
      , kinetic(disc)
    {
      potential.add_term(std::make_shared<ElasticTerm<3>>(
        std::map<dealii::types::material_id,
                 std::shared_ptr<const Material<3>>>{
          {0, create_material<3>("neo_hookean", scene.materials[0].constants)}}));
      // M: the Hessian of 1/2 v^T M v (the inertia term at dt = 1, chi = 0).
      const std::map<dealii::types::material_id, double> rho = {{0, 1000.0}};
      auto inertia = std::make_shared<InertiaTerm<3>>(disc, rho, false);
      disc.reinit_vector(u);
      VectorType zero(u), gradient(u);
      inertia->set_step(1.0, zero);
      kinetic.add_term(inertia);
      disc.reinit_matrix(mass);
      kinetic.evaluate(zero, EvaluationLevel::hessian, &gradient, &mass);
      // u_x = -strain X_x, which the clamp at x = 0 already satisfies.
      std::map<dealii::types::global_dof_index, dealii::Point<3>> support;
      dealii::DoFTools::map_dofs_to_support_points(disc.mapping,
                                                   disc.dof_handler, support);
      std::vector<dealii::types::global_dof_index> dofs(
        disc.fe.n_dofs_per_cell());
      for (const auto &cell : disc.dof_handler.active_cell_iterators())
        {
          cell->get_dof_indices(dofs);
          for (unsigned int i = 0; i < dofs.size(); ++i)
            if (disc.fe.system_to_component_index(i).first == 0)
              u[dofs[i]] = -strain * support.at(dofs[i])[0];
        }
      u.compress(dealii::VectorOperation::insert);
    }

    /** The oracle: the dense generalized eigenvalues of (H, M), ascending. */
    std::vector<double>
    dense_eigenvalues()
    {
      MatrixType hessian;
      disc.reinit_matrix(hessian);
      VectorType gradient(u);
      potential.evaluate(u, EvaluationLevel::hessian, &gradient, &hessian);
      const unsigned int             n = disc.dof_handler.n_dofs();
      dealii::LAPACKFullMatrix<double> A(n, n), B(n, n);
      for (auto e = hessian.begin(); e != hessian.end(); ++e)
        A(e->row(), e->column()) = e->value();
      for (auto e = mass.begin(); e != mass.end(); ++e)
        B(e->row(), e->column()) = e->value();
      std::vector<dealii::Vector<double>> vectors(n, dealii::Vector<double>(n));
      A.compute_generalized_eigenvalues_symmetric(B, vectors);
      std::vector<double> values(n);
      for (unsigned int i = 0; i < n; ++i)
        values[i] = A.eigenvalue(i).real();
      std::sort(values.begin(), values.end());
      return values;
    }

    MinimumCertificate
    certify(const std::string &method, const bool direction = true)
    {
      CertificateParameters parameters;
      parameters.method                = method;
      parameters.eigensolver_tolerance = 1e-4;
      parameters.eigensolver_iterations = 2000;
      LinearSolverParameters linear;
      linear.solver = "mumps";
      MinimumCertifier<3> certifier(parameters, linear, MultigridData{}, mass);
      return certifier.certify(potential, u, direction);
    }

    Scene                     scene;
    Discretization<3>         disc;
    IncrementalPotential<3>   potential, kinetic;
    MatrixType                mass;
    VectorType                u;
  };

  int
  count_negative(const std::vector<double> &values, const double threshold)
  {
    return std::count_if(values.begin(), values.end(),
                         [&](const double l) { return l < -threshold; });
  }

  TEST(MinimumCertifier, InertiaCountsTheNegativeEigenvaluesOfACompressedColumn)
  {
    CompressedColumn column(0.05);
    const std::vector<double> oracle = column.dense_eigenvalues();
    const MinimumCertificate  c      = column.certify("inertia");
    const int negative = count_negative(oracle, c.threshold);
    ASSERT_GE(negative, 1) << "the premise: 5% compression buckles it";
    EXPECT_EQ(c.negative_eigenvalues, negative);
    // The direction's eigenvalue is the smallest, from LOBPCG.
    EXPECT_NEAR(c.smallest_eigenvalue, oracle[0], 1e-6 * std::abs(oracle[0]));
    ASSERT_TRUE(c.has_direction) << c.message;
  }

  TEST(MinimumCertifier, EigensolverFindsTheSmallestEigenvalues)
  {
    CompressedColumn column(0.05);
    const std::vector<double> oracle = column.dense_eigenvalues();
    const MinimumCertificate  c      = column.certify("eigensolver");
    std::cout << "LOBPCG: " << c.eigensolver_iterations
              << " iterations, smallest " << c.smallest_eigenvalue
              << ", dense " << oracle[0] << ", " << oracle[1] << ", "
              << oracle[2] << "; negative " << count_negative(oracle, c.threshold)
              << "\n";
    const int negative = count_negative(oracle, c.threshold);
    // It computes 2 eigenpairs: it sees at most 2 of the negative ones.
    EXPECT_EQ(c.negative_eigenvalues, std::min(negative, 2));
    EXPECT_NEAR(c.smallest_eigenvalue, oracle[0], 1e-6 * std::abs(oracle[0]));
    ASSERT_TRUE(c.has_direction) << c.message;
    // The direction is an eigenvector of it: its Rayleigh quotient in the
    // pencil is the smallest eigenvalue.
    MatrixType hessian;
    column.disc.reinit_matrix(hessian);
    VectorType g(column.u), Hd(column.u), Md(column.u);
    column.potential.evaluate(column.u, EvaluationLevel::hessian, &g,
                              &hessian);
    hessian.vmult(Hd, c.direction);
    column.mass.vmult(Md, c.direction);
    EXPECT_NEAR((c.direction * Hd) / (c.direction * Md), oracle[0],
                1e-6 * std::abs(oracle[0]));
  }

  TEST(MinimumCertifier, TheReferenceStateIsAMinimum)
  {
    CompressedColumn column(0.0);
    const std::vector<double> oracle = column.dense_eigenvalues();
    ASSERT_GT(oracle[0], 0.0);
    for (const std::string method : {"inertia", "eigensolver"})
      {
        const MinimumCertificate c = column.certify(method);
        EXPECT_EQ(c.negative_eigenvalues, 0) << method;
        EXPECT_FALSE(c.has_direction) << method;
        if (method == "eigensolver")
          EXPECT_NEAR(c.smallest_eigenvalue, oracle[0], 1e-6 * oracle[0]);
      }
  }

  // Check = auto certifies exactly where it is free; 'auto' methods are
  // decided once, for the run's backend, solver and projection.
  TEST(MinimumCertifier, AutoCertifiesWhereItIsFreeOnly)
  {
    struct Case
    {
      std::string check, method, backend, solver, projection;
      std::string resolved_check, resolved_method;
      bool        free_only;
    };
    const std::vector<Case> cases = {
      {"auto", "auto", "newton", "mumps", "none", "final", "newton", true},
      {"auto", "eigensolver", "newton", "mumps", "none", "final", "newton",
       true},
      {"auto", "auto", "newton", "klu", "none", "never", "newton", true},
      {"auto", "auto", "newton", "cg", "none", "never", "newton", true},
      {"auto", "auto", "newton", "mumps", "quadrature_point", "never",
       "newton", true},
      {"auto", "auto", "kinsol", "mumps", "none", "never", "newton", true},
      {"final", "auto", "newton", "mumps", "none", "final", "newton", false},
      {"final", "auto", "newton", "cg", "none", "final", "inertia", false},
      {"final", "auto", "rol", "mumps", "none", "final", "inertia", false},
      {"final", "newton", "kinsol", "mumps", "none", "final", "inertia",
       false},
      {"final", "eigensolver", "newton", "cg", "none", "final",
       "eigensolver", false},
      {"never", "auto", "newton", "mumps", "none", "never", "newton", false},
    };
    for (const Case &c : cases)
      {
        CertificateParameters p;
        p.check  = c.check;
        p.method = c.method;
        const CertificateParameters r =
          resolve_certificate(p, c.backend, c.solver, c.projection);
        const std::string what = c.check + "/" + c.method + " with " +
                                 c.backend + ", " + c.solver + ", " +
                                 c.projection;
        EXPECT_EQ(r.check, c.resolved_check) << what;
        if (r.check != "never")
          EXPECT_EQ(r.method, c.resolved_method) << what;
        EXPECT_EQ(r.free_only, c.free_only) << what;
      }
  }
} // namespace
