#include <vbe/energy/load_parameters.h>

#include <deal.II/base/utilities.h>

#include <cctype>
#include <cstdlib>

namespace vbe
{
  namespace Patterns = dealii::Patterns;

  namespace
  {
    void
    declare_surface_load(dealii::ParameterHandler &prm,
                         const std::string        &name,
                         const std::string        &default_value,
                         const std::string        &meaning)
    {
      std::string term = name;
      term[0]          = static_cast<char>(std::tolower(term[0]));
      in_subsection(prm, name, [&]() {
        prm.declare_entry("Boundary ids",
                          "",
                          Patterns::List(Patterns::Integer(0, 255)),
                          "Boundary ids the load acts on (gmsh physical "
                          "lines/surfaces). Empty: the scene has no " +
                            term + " term.");
        prm.declare_entry(name, default_value, Patterns::Anything(), meaning);
      });
    }
  } // namespace

  bool
  LoadParameters::has_gravity() const
  {
    for (const double g : gravity)
      if (g != 0.0)
        return true;
    return false;
  }

  bool
  LoadParameters::has_body_force() const
  {
    for (const auto &e : dealii::Utilities::split_string_list(body_force, ';'))
      {
        char        *end   = nullptr;
        const double value = std::strtod(e.c_str(), &end);
        if (end == e.c_str() || *end != '\0' || value != 0.0)
          return true;
      }
    return false;
  }

  bool
  LoadParameters::time_dependent() const
  {
    return (has_body_force() && mentions_time(body_force)) ||
           (!traction.boundary_ids.empty() &&
            mentions_time(traction.expressions)) ||
           (!pressure.boundary_ids.empty() &&
            mentions_time(pressure.expressions));
  }

  void
  LoadParameters::declare_parameters(dealii::ParameterHandler &prm,
                                     const unsigned int        dimension)
  {
    in_subsection(prm, "Loads", [&]() {
      // Off unless asked for: a missing line must not add a load
      // (doc/loads.md, "Gravity is off by default").
      prm.declare_entry("Gravity",
                        zero_numbers(dimension),
                        Patterns::List(Patterns::Double(), 2, 3),
                        "Gravitational acceleration in m/s^2, dim "
                        "components, e.g. 0, 0, -9.81 (default: none). All "
                        "zero: the scene has no gravity term.");
      prm.declare_entry(
        "Body force",
        zero_expressions(dimension),
        Patterns::Anything(),
        "Body force density b(x, t) in N/m^3 of the reference volume (a dead "
        "load: potential -int b . u dV), dim expressions separated by ';' in "
        "x, y[, z] and t. All zero: the scene has no body-force term. Gravity "
        "is separate (it scales with each material's density).");
      declare_surface_load(
        prm,
        "Traction",
        zero_expressions(dimension),
        "Dead surface traction t(x, t) in N/m^2 of the reference area on the "
        "listed boundary ids (potential -int t . u dA): dim expressions "
        "separated by ';' in x, y[, z] and t.");
      declare_surface_load(
        prm,
        "Pressure",
        "0",
        "Dead pressure p(x, t) in N/m^2 on the listed boundary ids, acting "
        "against the outward normal N of the reference surface (traction "
        "-p N; positive pushes into the body; potential int p N . u dA), one "
        "expression in x, y[, z] and t. A follower pressure (along the "
        "current normal) has no potential in general and is not offered.");
    });
  }

  void
  LoadParameters::parse_parameters(dealii::ParameterHandler &prm,
                                   const ParseContext       &context)
  {
    in_subsection(prm, "Loads", [&]() {
      gravity    = parse_doubles(prm.get("Gravity"));
      body_force = prm.get("Body force");
      in_subsection(prm, "Traction", [&]() {
        traction.boundary_ids =
          parse_ids<dealii::types::boundary_id>(prm.get("Boundary ids"));
        traction.expressions = prm.get("Traction");
      });
      in_subsection(prm, "Pressure", [&]() {
        pressure.boundary_ids =
          parse_ids<dealii::types::boundary_id>(prm.get("Boundary ids"));
        pressure.expressions = prm.get("Pressure");
      });
    });
    if (gravity.size() != context.dimension)
      context.fail("Loads/Gravity",
                   "needs " + std::to_string(context.dimension) +
                     " components (got " + std::to_string(gravity.size()) +
                     ")");
  }

  void
  LoadParameters::check_expressions(const ParseContext &context) const
  {
    const std::string variables = context.space_time_variables();
    vbe::check_expressions(context, "Loads/Body force", body_force, variables);
    if (!traction.boundary_ids.empty())
      vbe::check_expressions(context, "Loads/Traction/Traction",
                             traction.expressions, variables);
    if (!pressure.boundary_ids.empty())
      vbe::check_expressions(context, "Loads/Pressure/Pressure",
                             pressure.expressions, variables, 1);
  }
} // namespace vbe
