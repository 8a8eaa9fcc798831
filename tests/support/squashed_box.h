#pragma once

// A Q1 box (clamped at x = 0) squashed along z until its top face comes
// within d_hat of its bottom face, with a small random wrinkle on every
// free dof: a body whose surface primitives are in contact with each
// other (self contact), for the tests of the surface contact term.

#include <vbe/energy/contact_parameters.h>
#include <vbe/experiment/scene.h>
#include <vbe/fem/discretization.h>

#include <deal.II/dofs/dof_tools.h>

#include "box_scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <string>

namespace vbe_test
{
  using namespace vbe;

  constexpr double height = 0.4;
  constexpr double gap    = 0.01;
  constexpr double d_hat  = 0.02;

  struct SquashedBox
  {
    /** @p layers: cells across the height (1: the top and bottom faces
     * share cells, and so their couplings are the cells' already). */
    explicit SquashedBox(const unsigned int layers = 1)
      : scene(vbe_test::neo_hookean_box(
          3, 1, "2, 1, " + std::to_string(layers) +
                  " : 0, 0, 0 : 1, 0.5, 0.4 : true"))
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

  /**
   * Central differences at s.u along random free directions w with step
   * 1e-7 gap: (E(u + h w) - E(u - h w)) / 2h against g . w (relative 1e-6
   * + @p absolute), and the difference of the gradients against H w (1e-5
   * of |H w|). @p value_and_gradient(u, g) returns E(u) and writes its
   * gradient (compressed) into g.
   */
  template <typename ValueAndGradient>
  void
  expect_derivatives_match(const SquashedBox &s,
                           const VectorType  &g,
                           const MatrixType  &H,
                           ValueAndGradient   value_and_gradient,
                           const unsigned int seed,
                           const int          directions,
                           const double       absolute)
  {
    std::mt19937 rng(seed);
    const double h = 1e-7 * gap;
    for (int k = 0; k < directions; ++k)
      {
        const VectorType w = s.random_direction(rng);
        VectorType       up(s.u), um(s.u), gp, gm, Hw;
        up.add(h, w);
        um.add(-h, w);
        s.disc.reinit_vector(gp);
        s.disc.reinit_vector(gm);
        s.disc.reinit_vector(Hw);
        const double ep          = value_and_gradient(up, gp);
        const double em          = value_and_gradient(um, gm);
        const double directional = g * w;
        EXPECT_NEAR((ep - em) / (2 * h), directional,
                    1e-6 * std::abs(directional) + absolute);
        H.vmult(Hw, w);
        VectorType fd(gp);
        fd -= gm;
        fd /= 2 * h;
        fd -= Hw;
        EXPECT_LT(fd.linfty_norm(), 1e-5 * Hw.linfty_norm());
      }
  }
} // namespace vbe_test
