#include <vbe/energy/load_parameters.h>

namespace vbe
{
  namespace Patterns = dealii::Patterns;

  bool
  LoadParameters::has_gravity() const
  {
    for (const double g : gravity)
      if (g != 0.0)
        return true;
    return false;
  }

  void
  LoadParameters::declare_parameters(dealii::ParameterHandler &prm,
                                     const unsigned int        dimension)
  {
    in_subsection(prm, "Loads", [&]() {
      prm.declare_entry("Gravity",
                        dimension == 2 ? "0, -9.81" : "0, 0, -9.81",
                        Patterns::List(Patterns::Double(), 2, 3),
                        "Gravitational acceleration in m/s^2, dim "
                        "components (default: -9.81 along the last axis). All zero: the scene has no gravity "
                        "term.");
    });
  }

  void
  LoadParameters::parse_parameters(dealii::ParameterHandler &prm,
                                   const ParseContext       &context)
  {
    in_subsection(prm, "Loads", [&]() {
      gravity = parse_doubles(prm.get("Gravity"));
    });
    if (gravity.size() != context.dimension)
      context.fail("Loads/Gravity",
                   "needs " + std::to_string(context.dimension) +
                     " components (got " + std::to_string(gravity.size()) +
                     ")");
  }
} // namespace vbe
