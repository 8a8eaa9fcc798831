// The contact term between surface primitives on the global vectors
// (issue 24): a Q1 box (clamped at x = 0) squashed along z until its top
// face comes within d_hat of its bottom face, so that the barrier acts
// between primitives of one body (self contact). Along random directions
// that leave the clamped dofs alone, the gradient against central
// differences of the value and the Hessian (in a matrix whose pattern is
// the cells' plus couplings()) against central differences of the
// gradient; the same on 2 ranks (unit_contact_surface_np2; 3 ranks pass
// too). Without self
// contact the one body has no pairs. The feasible step stops the top face
// before it meets the bottom one.

#include <vbe/energy/surface_contact_term.h>
#include <vbe/experiment/scene.h>
#include <vbe/fem/discretization.h>

#include <deal.II/dofs/dof_tools.h>

#include "box_scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>

namespace
{
  using namespace vbe;

  constexpr double height = 0.4;
  constexpr double gap    = 0.01;
  constexpr double d_hat  = 0.02;

  struct Squashed
  {
    Squashed()
      : scene(vbe_test::neo_hookean_box(
          3, 1, "2, 1, 1 : 0, 0, 0 : 1, 0.5, 0.4 : true"))
      , disc(discretization_settings(scene), MPI_COMM_WORLD)
    {
      parameters.barrier_distance  = d_hat;
      parameters.barrier_stiffness = 1e5;
      disc.reinit_vector(u);
      // u_z = -(height - gap) z / height: the top face ends gap above the
      // bottom one; and a small random wrinkle on every free dof.
      std::map<dealii::types::global_dof_index, dealii::Point<3>> support;
      dealii::DoFTools::map_dofs_to_support_points(disc.mapping,
                                                   disc.dof_handler, support);
      std::mt19937                           rng(4);
      std::uniform_real_distribution<double> wrinkle(-0.1 * gap, 0.1 * gap);
      for (const auto dof : disc.owned_dofs)
        {
          if (disc.homogeneous_constraints.is_constrained(dof))
            continue;
          const auto  &X = support.at(dof);
          const bool   z = component_of(dof) == 2;
          u[dof] = (z ? -(height - gap) * X[2] / height : 0.0) + wrinkle(rng);
        }
      u.compress(dealii::VectorOperation::insert);
    }

    unsigned int
    component_of(const dealii::types::global_dof_index dof) const
    {
      // FESystem of 3 FE_Q: the component of a dof at a support point.
      std::vector<dealii::types::global_dof_index> dofs(
        disc.fe.n_dofs_per_cell());
      for (const auto &cell : disc.dof_handler.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            cell->get_dof_indices(dofs);
            for (unsigned int i = 0; i < dofs.size(); ++i)
              if (dofs[i] == dof)
                return disc.fe.system_to_component_index(i).first;
          }
      return 0;
    }

    VectorType
    random_direction(std::mt19937 &rng) const
    {
      VectorType                             w;
      std::uniform_real_distribution<double> r(-1, 1);
      disc.reinit_vector(w);
      for (const auto dof : disc.owned_dofs)
        if (!disc.homogeneous_constraints.is_constrained(dof))
          w[dof] = r(rng);
      w.compress(dealii::VectorOperation::insert);
      return w;
    }

    Scene             scene;
    Discretization<3> disc;
    ContactParameters parameters;
    VectorType        u;
  };

  TEST(SurfaceContactTerm, DerivativesSelfContact)
  {
    Squashed                     s;
    const SurfaceContactTerm<3>  term(s.disc, s.parameters, 1e6, true);
    VectorType                   g;
    MatrixType                   H;
    s.disc.reinit_vector(g);
    s.disc.reinit_matrix(H, term.couplings(s.u));
    const auto v = term.add(s.u, EvaluationLevel::hessian, &g, &H);
    g.compress(dealii::VectorOperation::add);
    H.compress(dealii::VectorOperation::add);
    ASSERT_TRUE(v.feasible);
    ASSERT_LT(v.min_distance, d_hat);
    ASSERT_GT(v.value, 0.0);

    std::mt19937 rng(9);
    const double h = 1e-7 * gap;
    for (int k = 0; k < 5; ++k)
      {
        const VectorType w = s.random_direction(rng);
        VectorType       up(s.u), um(s.u), gp, gm, Hw;
        up.add(h, w);
        um.add(-h, w);
        s.disc.reinit_vector(gp);
        s.disc.reinit_vector(gm);
        s.disc.reinit_vector(Hw);
        const double ep = term.add(up, EvaluationLevel::gradient, &gp, nullptr).value;
        const double em = term.add(um, EvaluationLevel::gradient, &gm, nullptr).value;
        gp.compress(dealii::VectorOperation::add);
        gm.compress(dealii::VectorOperation::add);
        const double directional = g * w;
        EXPECT_NEAR((ep - em) / (2 * h), directional,
                    1e-6 * std::abs(directional) + 1e-12);
        H.vmult(Hw, w);
        VectorType fd(gp);
        fd -= gm;
        fd /= 2 * h;
        fd -= Hw;
        EXPECT_LT(fd.linfty_norm(), 1e-5 * Hw.linfty_norm());
      }
  }

  TEST(SurfaceContactTerm, NoPairsWithinOneBodyWithoutSelfContact)
  {
    Squashed                    s;
    const SurfaceContactTerm<3> term(s.disc, s.parameters, 1e6, false);
    EXPECT_TRUE(term.couplings(s.u).empty());
    EXPECT_EQ(term.add(s.u, EvaluationLevel::value, nullptr, nullptr).value, 0.0);
  }

  // Squashing on by twice the gap along the same field: the top face
  // would pass through the bottom one at step 1/2; the feasible step
  // stops it before, and well after 0 (ACCD reports at about 0.9 of it).
  TEST(SurfaceContactTerm, FeasibleStepStopsBeforeTheBottom)
  {
    Squashed                    s;
    const SurfaceContactTerm<3> term(s.disc, s.parameters, 1e6, true);
    VectorType                  dx;
    s.disc.reinit_vector(dx);
    for (const auto dof : s.disc.owned_dofs)
      if (!s.disc.homogeneous_constraints.is_constrained(dof) &&
          s.component_of(dof) == 2)
        dx[dof] = s.u[dof] * 2 * gap / (height - gap); // z-scaled like u
    dx.compress(dealii::VectorOperation::insert);
    const double a = term.max_feasible_step(s.u, dx, 1.0);
    EXPECT_LT(a, 0.5 + 0.1);
    EXPECT_GT(a, 0.1);
    const auto x = term.positions(s.u);
    EXPECT_EQ(x.size(), term.surface().vertices.size());
  }
} // namespace
