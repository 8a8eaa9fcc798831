#include <vbe/time/time_parameters.h>

namespace vbe
{
  namespace Patterns = dealii::Patterns;

  void
  InitialConditionParameters::declare_parameters(dealii::ParameterHandler &prm,
                                                 const unsigned int dimension)
  {
    in_subsection(prm, "Initial conditions", [&]() {
      prm.declare_entry("Initial displacement",
                        zero_expressions(dimension),
                        Patterns::Anything(),
                        "Initial displacement u_0(x): dim expressions "
                        "separated by ';' in x, y (, z); default zero.");
      prm.declare_entry("Initial velocity",
                        zero_expressions(dimension),
                        Patterns::Anything(),
                        "Initial velocity v_0(x): dim expressions separated "
                        "by ';' in x, y (, z); default zero.");
    });
  }

  void
  InitialConditionParameters::parse_parameters(dealii::ParameterHandler &prm,
                                               const ParseContext &)
  {
    in_subsection(prm, "Initial conditions", [&]() {
      displacement = prm.get("Initial displacement");
      velocity     = prm.get("Initial velocity");
    });
  }

  void
  InitialConditionParameters::check_expressions(
    const ParseContext &context) const
  {
    vbe::check_expressions(context,
                           "Initial conditions/Initial displacement",
                           displacement,
                           context.space_variables());
    vbe::check_expressions(context,
                           "Initial conditions/Initial velocity",
                           velocity,
                           context.space_variables());
  }

  void
  TimeParameters::declare_parameters(dealii::ParameterHandler &prm)
  {
    in_subsection(prm, "Time", [&]() {
      prm.declare_entry("Quasi-static",
                        "false",
                        Patterns::Bool(),
                        "Solve a sequence of static equilibria (no inertia "
                        "term); 'Time step' then is the load step.");
      prm.declare_entry("Time step",
                        "0.01",
                        Patterns::Double(),
                        "Time step dt in s; must be positive.");
      prm.declare_entry("End time",
                        "1",
                        Patterns::Double(),
                        "Simulated time in s; must be positive.");
      prm.declare_entry("Minimum time step",
                        "1e-6",
                        Patterns::Double(),
                        "A step that fails is retried with dt halved down to "
                        "this; below it the run stops with a report.");
      prm.declare_entry("Time step growth factor",
                        "2",
                        Patterns::Double(1),
                        "After a successful step dt grows back by this "
                        "factor, up to 'Time step'.");
    });
  }

  void
  TimeParameters::parse_parameters(dealii::ParameterHandler &prm,
                                   const ParseContext       &context)
  {
    in_subsection(prm, "Time", [&]() {
      quasi_static      = prm.get_bool("Quasi-static");
      time_step         = prm.get_double("Time step");
      end_time          = prm.get_double("End time");
      minimum_time_step = prm.get_double("Minimum time step");
      growth_factor     = prm.get_double("Time step growth factor");
    });
    if (!(time_step > 0))
      context.fail("Time/Time step",
                   "must be positive (got " + std::to_string(time_step) + ")");
    if (!(end_time > 0))
      context.fail("Time/End time", "must be positive");
    if (!(minimum_time_step > 0) || minimum_time_step > time_step)
      context.fail("Time/Minimum time step",
                   "must be positive and not larger than Time step");
  }
} // namespace vbe
