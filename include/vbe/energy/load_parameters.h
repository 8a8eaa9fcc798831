#pragma once

#include <vbe/base/parameter_tools.h>

#include <deal.II/base/types.h>

#include <string>
#include <vector>

namespace vbe
{
  /** Section "Loads": the external forces, each an energy term that exists
   * only when the scene declares it. */
  struct LoadParameters
  {
    std::vector<double> gravity; // dim components; all zero means no term
    /** Body force density b(x, t) in N/m^3: dim expressions separated by
     * ';'; all literally zero means no term. */
    std::string body_force;

    /** A dead load on boundary faces: dim traction expressions, or one
     * pressure expression; no boundary ids means no term. */
    struct SurfaceLoad
    {
      std::vector<dealii::types::boundary_id> boundary_ids;
      std::string                             expressions;
    };
    SurfaceLoad traction; // t(x, t) in N/m^2
    SurfaceLoad pressure; // p(x, t) in N/m^2 along the reference normal

    bool
    has_gravity() const;
    bool
    has_body_force() const;
    /** Whether a declared body force, traction or pressure depends on t. */
    bool
    time_dependent() const;

    static void
    declare_parameters(dealii::ParameterHandler &prm,
                       unsigned int              dimension = 3);
    void
    parse_parameters(dealii::ParameterHandler &prm, const ParseContext &context);
    /** Evaluates the declared expressions once (InputError if one fails). */
    void
    check_expressions(const ParseContext &context) const;
  };
} // namespace vbe
