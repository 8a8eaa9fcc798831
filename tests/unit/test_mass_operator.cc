// The mass operator matrix-free against the assembled mass matrix.
//
// Both integrate rho N_i N_j with the same quadrature, so M v agrees to the
// round-off of the sums (1e-12 of |M v|) on every free row, whatever v
// holds on the constrained dofs (the condensed matrix's columns there are
// zero, and the matrix-free read skips them); a density from the wrong
// material or a missed JxW is O(1). Independently of both, the mass of a
// free body, t^T M t for a translation t, is sum rho V exactly (the shape
// functions sum to one). The solve M a = f of both to 1e-13 agrees to
// cond(M) 1e-13 (cond of a Q2 mass matrix: below 1e2).

#include <vbe/energy/incremental_potential.h>
#include <vbe/energy/inertia_term.h>
#include <vbe/energy/mass_operator.h>
#include <vbe/fem/discretization.h>

#include "box_scene.h"

#include <gtest/gtest.h>

#include <cmath>

namespace
{
  using namespace vbe;

  /** A 1 x 0.5 x 0.4 box at Q2, rho = 1000 for x < 0.5 and 250 beyond,
   * clamped at x = 0 or free; its kinetic energy 1/2 v^T M v. */
  struct MassBox
  {
    explicit MassBox(const bool clamped, const bool lumped = false)
      : scene(make_scene(clamped))
      , disc(vbe::discretization_settings(scene), MPI_COMM_WORLD)
      , kinetic(disc)
    {
      for (const auto &cell : disc.triangulation.active_cell_iterators())
        cell->set_material_id(cell->center()[0] > 0.5 ? 1 : 0);
      auto inertia = std::make_shared<InertiaTerm<3>>(
        disc, std::map<dealii::types::material_id, double>{{0, 1000.0},
                                                           {1, 250.0}},
        lumped);
      VectorType zero;
      disc.reinit_vector(zero);
      inertia->set_step(1.0, zero);
      kinetic.add_term(inertia);
    }

    static Scene
    make_scene(const bool clamped)
    {
      Scene s = vbe_test::neo_hookean_box(
        3, 2, "4, 2, 2 : 0, 0, 0 : 1, 0.5, 0.4 : true");
      if (!clamped)
        s.boundary.clamped_ids.clear();
      return s;
    }

    /** sin(1 + i) on every owned dof, the constrained ones included. */
    VectorType
    test_vector() const
    {
      VectorType v;
      disc.reinit_vector(v);
      for (const auto i : disc.owned_dofs)
        v[i] = std::sin(1.0 + i);
      v.compress(dealii::VectorOperation::insert);
      return v;
    }

    Scene                   scene;
    Discretization<3>       disc;
    IncrementalPotential<3> kinetic;
  };

  TEST(MassOperator, MatrixFreeProductIsTheAssembledMatrixOnFreeRows)
  {
    MassBox            box(true);
    MassOperator<3>    assembled(box.kinetic), matrix_free(box.kinetic);
    matrix_free.use_matrix_free();
    const VectorType v = box.test_vector();
    VectorType       Mv, Mv_free;
    box.disc.reinit_vector(Mv);
    box.disc.reinit_vector(Mv_free);
    assembled.vmult(Mv, v);
    matrix_free.vmult(Mv_free, v);
    double largest = 0, difference = 0, constrained_error = 0,
           largest_free_diagonal = 0;
    for (const auto i : box.disc.owned_dofs)
      if (box.disc.homogeneous_constraints.is_constrained(i))
        constrained_error = std::max(
          constrained_error, std::abs(Mv_free[i] - matrix_free.scale() * v[i]));
      else
        {
          largest    = std::max(largest, std::abs(Mv[i]));
          difference = std::max(difference, std::abs(Mv[i] - Mv_free[i]));
          largest_free_diagonal = std::max(largest_free_diagonal,
                                           assembled.matrix().diag_element(i));
        }
    largest    = dealii::Utilities::MPI::max(largest, MPI_COMM_WORLD);
    difference = dealii::Utilities::MPI::max(difference, MPI_COMM_WORLD);
    largest_free_diagonal =
      dealii::Utilities::MPI::max(largest_free_diagonal, MPI_COMM_WORLD);
    ASSERT_GT(largest, 0.0);
    EXPECT_LE(difference, 1e-12 * largest);
    EXPECT_EQ(constrained_error, 0.0);
    // The matrix-free scale is the largest free diagonal entry of M.
    EXPECT_NEAR(matrix_free.scale(), largest_free_diagonal,
                1e-12 * largest_free_diagonal);
  }

  TEST(MassOperator, TranslationsCarryTheBodysMass)
  {
    MassBox           box(false);
    const double      mass = 1000.0 * 0.1 + 250.0 * 0.1; // rho V per half
    MassOperator<3>   assembled(box.kinetic), matrix_free(box.kinetic);
    matrix_free.use_matrix_free();
    for (const MassOperator<3> *m : {&assembled, &matrix_free})
      for (unsigned int d = 0; d < 3; ++d)
        {
          VectorType t, Mt;
          box.disc.reinit_vector(t);
          box.disc.reinit_vector(Mt);
          std::vector<dealii::types::global_dof_index> dofs(
            box.disc.fe.n_dofs_per_cell());
          for (const auto &cell : box.disc.dof_handler.active_cell_iterators())
            if (cell->is_locally_owned())
              {
                cell->get_dof_indices(dofs);
                for (unsigned int i = 0; i < dofs.size(); ++i)
                  if (box.disc.dof_component[i] == d &&
                      box.disc.owned_dofs.is_element(dofs[i]))
                    t[dofs[i]] = 1.0;
              }
          t.compress(dealii::VectorOperation::insert);
          m->vmult(Mt, t);
          EXPECT_NEAR(Mt * t, mass, 1e-12 * mass)
            << (m->is_matrix_free() ? "matrix-free" : "assembled")
            << ", component " << d;
        }
  }

  TEST(MassOperator, MatrixFreeSolveIsTheAssembledSolve)
  {
    MassBox         box(true);
    MassOperator<3> assembled(box.kinetic), matrix_free(box.kinetic);
    matrix_free.use_matrix_free();
    VectorType f = box.test_vector();
    box.disc.homogeneous_constraints.set_zero(f);
    VectorType a, a_free, residual;
    box.disc.reinit_vector(a);
    box.disc.reinit_vector(a_free);
    box.disc.reinit_vector(residual);
    assembled.solve(a, f);
    matrix_free.solve(a_free, f);
    // cond(M) < 1e2 and both stop at 1e-13 |f|: 1e-10 leaves a margin.
    residual = a;
    residual -= a_free;
    EXPECT_LE(residual.linfty_norm(), 1e-10 * a.linfty_norm());
    assembled.matrix().vmult(residual, a_free);
    residual -= f;
    box.disc.homogeneous_constraints.set_zero(residual);
    EXPECT_LE(residual.l2_norm(), 1e-12 * f.l2_norm());
  }

  TEST(MassOperator, RefusesTheLumpedMassMatrixFree)
  {
    MassBox         box(true, true);
    MassOperator<3> mass(box.kinetic);
    EXPECT_THROW(mass.use_matrix_free(), std::invalid_argument);
    EXPECT_FALSE(mass.is_matrix_free());
  }
} // namespace
