#pragma once

#include <vbe/base/parameter_tools.h>

#include <deal.II/base/types.h>

#include <string>
#include <vector>

namespace vbe
{
  /** Section "Contact": rigid analytic obstacles the body may touch and
   * never penetrates, and contact between bodies and within one; each
   * barrier term exists only when the scene asks for it. */
  struct ContactParameters
  {
    /** A half-space or a ball the body stays out of. */
    struct Obstacle
    {
      enum class Kind
      {
        plane, // free side: n . x >= offset(t), n of unit length
        sphere // free side: |x - c(t)| >= radius
      };
      Kind                kind = Kind::plane;
      std::vector<double> normal;      // plane: dim numbers, normalized
      std::string         expressions; // plane: offset(t); sphere: dim
                                       // centre expressions joined by ';'
      double              radius = 0.0;
      bool                moves  = false; // whether the expressions name t
    };
    std::vector<Obstacle> obstacles;
    /** Boundary ids of the body that may touch; empty: all of its surface. */
    std::vector<dealii::types::boundary_id> boundary_ids;
    double barrier_distance  = 0.0; // d_hat in m; 0: 1e-3 x body diagonal
    double barrier_stiffness = 0.0; // kappa in Pa/m; 0: automatic
    bool   adaptive_stiffness = true;
    /** Coulomb friction (IPC's lagged, smoothed model); 0: frictionless. */
    double friction_coefficient = 0.0;
    double friction_velocity    = 1e-3; // eps_v in m/s: below it, sticking
    /** Contact between the surfaces of different bodies; and within one. */
    bool between_bodies = false;
    bool self_contact   = false;

    /** Whether the scene has the obstacle term. */
    bool
    has_obstacles() const
    {
      return !obstacles.empty();
    }
    /** Whether the scene has the term between surface primitives. */
    bool
    between_surfaces() const
    {
      return between_bodies || self_contact;
    }
    bool
    moving() const;

    static void
    declare_parameters(dealii::ParameterHandler &prm);
    void
    parse_parameters(dealii::ParameterHandler &prm, const ParseContext &context);
    /** Evaluates the obstacles' expressions once (InputError if one fails). */
    void
    check_expressions(const ParseContext &context) const;
  };
} // namespace vbe
