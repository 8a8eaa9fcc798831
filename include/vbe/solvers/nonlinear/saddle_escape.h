#pragma once

#include <vbe/energy/incremental_potential.h>

#include <string>

namespace vbe
{
  /** What one move along negative curvature did. */
  struct EscapeReport
  {
    bool         moved              = false;
    double       step               = 0.0; // max |s alpha d| of the move
    double       energy_before      = 0.0;
    double       energy_after       = 0.0;
    unsigned int energy_evaluations = 0;
    std::string  reason; // why it did not move
  };

  /**
   * Moves @p u off a saddle of E along the negative-curvature direction
   * @p d (an eigenvector of a negative eigenvalue): E(u + a d) falls like
   * a^2 lambda / 2 for small a on either side. Both signs are tried at the
   * same length, starting at @p first_move (max norm, e.g. 1% of the body)
   * and halving until one of them is still falling there (slope g.d < 0,
   * E not above its start beyond round-off: near a critical load the fall
   * itself is below E's round-off, the slope is not); the lower side is
   * taken (d's own sign where both are equal), and the step doubles while
   * E keeps falling. Every trial lies in the feasible set (J > 0, no
   * contact crossed). u changes only if a falling point was found.
   */
  template <int dim>
  EscapeReport
  escape_saddle(const IncrementalPotential<dim> &potential,
                VectorType                      &u,
                const VectorType                &d,
                double                           first_move,
                unsigned int                     max_halvings);
} // namespace vbe
