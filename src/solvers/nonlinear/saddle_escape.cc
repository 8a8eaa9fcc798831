#include <vbe/solvers/nonlinear/saddle_escape.h>

#include <cmath>
#include <limits>

namespace vbe
{
  namespace
  {
    /** E and its slope g.d at u + a d; E = +inf where a crosses the
     * feasible set. */
    struct PointOnLine
    {
      double energy = std::numeric_limits<double>::infinity();
      double slope  = 0.0;
    };

    template <int dim>
    PointOnLine
    point_along(const IncrementalPotential<dim> &potential,
                const VectorType                &u,
                const VectorType                &d,
                const double                     a,
                VectorType                      &trial,
                VectorType                      &gradient,
                EscapeReport                    &report)
    {
      PointOnLine point;
      if (potential.max_feasible_step(u, d, a) <= a)
        return point;
      trial = u;
      trial.add(a, d);
      ++report.energy_evaluations;
      const PotentialValue value =
        potential.evaluate(trial, EvaluationLevel::gradient, &gradient);
      if (value.feasible && std::isfinite(value.value))
        {
          point.energy = value.value;
          point.slope  = gradient * d;
        }
      return point;
    }
  } // namespace

  template <int dim>
  EscapeReport
  escape_saddle(const IncrementalPotential<dim> &potential,
                VectorType                      &u,
                const VectorType                &d,
                const double                     first_move,
                const unsigned int               max_halvings)
  {
    EscapeReport report;
    const Discretization<dim> &disc = potential.discretization();
    VectorType trial, gradient, minus_d(d);
    disc.reinit_vector(trial);
    disc.reinit_vector(gradient);
    minus_d *= -1.0;
    const PotentialValue start = potential.evaluate(u, EvaluationLevel::value);
    ++report.energy_evaluations;
    report.energy_before = report.energy_after = start.value;
    const double noise =
      100 * std::numeric_limits<double>::epsilon() * start.magnitude;
    // E(u + a d) falls on (0, a] if it is still falling at a (slope < 0,
    // from a slope of ~0 at the saddle and negative curvature) and has not
    // risen beyond its round-off: near the critical load the fall is below
    // E's round-off, but the slope, a gradient, is exact to far less.
    const auto falls = [&](const PointOnLine &p) {
      return p.slope < 0 && p.energy <= start.value + noise;
    };
    double      a = first_move / std::max(d.linfty_norm(), 1e-300);
    PointOnLine plus, minus;
    for (unsigned int k = 0;; ++k, a *= 0.5)
      {
        plus  = point_along(potential, u, d, a, trial, gradient, report);
        minus = point_along(potential, u, minus_d, a, trial, gradient, report);
        if (falls(plus) || falls(minus) || k == max_halvings)
          break;
      }
    if (!falls(plus) && !falls(minus))
      {
        report.reason = "E does not fall along the negative-curvature "
                        "direction";
        return report;
      }
    // The lower side; where both are equal to round-off (a symmetric
    // body's mirror branches), d's own sign, which the eigensolver makes
    // canonical: the same branch with every linear solver and rank count.
    const bool take_plus =
      falls(plus) && (!falls(minus) || !(minus.energy < plus.energy - noise));
    const VectorType &direction = take_plus ? d : minus_d;
    PointOnLine       here      = take_plus ? plus : minus;
    // Farther while E keeps falling: the buckled state lies at a finite
    // distance, often far beyond the first trial.
    for (unsigned int j = 0; j < 30; ++j)
      {
        const PointOnLine farther =
          point_along(potential, u, direction, 2 * a, trial, gradient, report);
        if (!falls(farther) || farther.energy > here.energy + noise)
          break;
        a *= 2;
        here = farther;
      }
    u.add(a, direction);
    report.moved        = true;
    report.step         = a * direction.linfty_norm();
    report.energy_after = here.energy;
    return report;
  }

  template EscapeReport
  escape_saddle<2>(const IncrementalPotential<2> &, VectorType &,
                   const VectorType &, double, unsigned int);
  template EscapeReport
  escape_saddle<3>(const IncrementalPotential<3> &, VectorType &,
                   const VectorType &, double, unsigned int);
} // namespace vbe
