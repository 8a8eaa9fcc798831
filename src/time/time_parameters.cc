#include <vbe/time/integration_scheme.h>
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
                        "factor, up to 'Time step' (with 'Adaptive', the "
                        "controller's growth is capped by it).");
      prm.declare_entry("Integrator",
                        "backward_euler",
                        Patterns::Selection(integration_scheme_names()),
                        "The time integrator, each an incremental potential "
                        "minimized per step (doc/integrators.md): " +
                          integration_scheme_descriptions() +
                          ". A quasi-static scene has no inertia: every "
                          "integrator is the same sequence of equilibria.");
      prm.declare_entry("Adaptive",
                        "false",
                        Patterns::Bool(),
                        "Control dt by the integrator's local error "
                        "estimate of the displacement (PI controller; a "
                        "step above 'Error tolerance' is rejected and "
                        "redone); 'Time step' is then the first dt.");
      prm.declare_entry("Error tolerance",
                        "1e-4",
                        Patterns::Double(),
                        "With 'Adaptive': the largest local error estimate "
                        "of the displacement in one step, max over the "
                        "free dofs, in m.");
      prm.declare_entry("Maximum time step",
                        "0",
                        Patterns::Double(0),
                        "With 'Adaptive': the largest dt in s (0: no limit "
                        "but the end and output times).");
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
      integrator        = prm.get("Integrator");
      adaptive          = prm.get_bool("Adaptive");
      error_tolerance   = prm.get_double("Error tolerance");
      maximum_time_step = prm.get_double("Maximum time step");
    });
    if (!(time_step > 0))
      context.fail("Time/Time step",
                   "must be positive (got " + std::to_string(time_step) + ")");
    if (!(end_time > 0))
      context.fail("Time/End time", "must be positive");
    if (!(minimum_time_step > 0) || minimum_time_step > time_step)
      context.fail("Time/Minimum time step",
                   "must be positive and not larger than Time step");
    if (adaptive && quasi_static)
      context.fail("Time/Adaptive",
                   "needs inertia: a quasi-static scene has no motion to "
                   "estimate a time error from");
    if (adaptive && !(error_tolerance > 0))
      context.fail("Time/Error tolerance", "must be positive");
    if (adaptive && maximum_time_step > 0 && maximum_time_step < time_step)
      context.fail("Time/Maximum time step",
                   "must be 0 or not smaller than Time step");
  }
} // namespace vbe
