#include <vbe/experiment/comparison_parameters.h>

#include <deal.II/base/utilities.h>

#include <stdexcept>

namespace vbe
{
  namespace Patterns = dealii::Patterns;

  ComparisonParameters::Variant
  ComparisonParameters::parse_variant(const std::string &text)
  {
    const auto colon = text.find(':');
    if (colon == std::string::npos)
      throw std::invalid_argument("variant '" + text +
                                  "' has no 'label:' in front");
    Variant v;
    v.label = dealii::Utilities::trim(text.substr(0, colon));
    if (v.label.empty() ||
        v.label.find_first_not_of("abcdefghijklmnopqrstuvwxyz"
                                  "ABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-+.") !=
          std::string::npos)
      throw std::invalid_argument("variant label '" + v.label +
                                  "' must be letters, digits, _-+.");
    for (const auto &a :
         dealii::Utilities::split_string_list(text.substr(colon + 1), '&'))
      {
        if (a.find('=') == std::string::npos)
          throw std::invalid_argument("in variant '" + v.label + "': '" + a +
                                      "' is not Subsection/Entry=value");
        v.overrides.push_back(a);
      }
    return v;
  }

  void
  ComparisonParameters::declare_parameters(dealii::ParameterHandler &prm)
  {
    in_subsection(prm, "Comparison", [&]() {
      prm.declare_entry(
        "Variants",
        "",
        Patterns::Anything(),
        "What `vbe compare` runs: variants separated by ';', each 'label: "
        "Subsection/Entry=value & Subsection/Entry=value ...' (the same "
        "paths as --set). Example: 'kinsol-ls: Nonlinear solver/Backend="
        "kinsol & Nonlinear solver/KINSOL/Strategy=linesearch'. `vbe "
        "compare --variant '...'` adds variants after these (it does not "
        "replace them).");
      prm.declare_entry("Reference tolerance",
                        "1e-11",
                        Patterns::Double(0),
                        "The reference run is Newton with the scene's "
                        "convergence test at this tolerance.");
      prm.declare_entry("Reference time step divisor",
                        "1",
                        Patterns::Integer(1, 64),
                        "The reference uses Time step / this. Errors are "
                        "then measured at the times both runs share.");
      prm.declare_entry("Reference refinements",
                        "0",
                        Patterns::Integer(0, 4),
                        "Extra global refinements of the reference mesh.");
      prm.declare_entry("History step",
                        "1",
                        Patterns::Integer(0),
                        "Step whose gradient norm per iteration is plotted "
                        "for every variant.");
      prm.declare_entry("Repeats",
                        "1",
                        Patterns::Integer(1, 20),
                        "Runs per variant: the fastest wall time is "
                        "reported with the slowest (the answers are the "
                        "same bits).");
      prm.declare_entry("Directory",
                        "",
                        Patterns::Anything(),
                        "Where comparison.csv, comparison.md and "
                        "comparison.png go (the runs themselves write into "
                        "<Output/Directory>/comparison-runs/<label>); empty: "
                        "<Output/Directory>/comparison.");
    });
  }

  void
  ComparisonParameters::parse_parameters(dealii::ParameterHandler &prm,
                                         const ParseContext       &context)
  {
    in_subsection(prm, "Comparison", [&]() {
      variants.clear();
      for (const auto &v :
           dealii::Utilities::split_string_list(prm.get("Variants"), ';'))
        {
          try
            {
              variants.push_back(parse_variant(v));
            }
          catch (const std::invalid_argument &e)
            {
              context.fail("Comparison/Variants", e.what());
            }
        }
      reference_tolerance = prm.get_double("Reference tolerance");
      reference_time_step_divisor =
        prm.get_integer("Reference time step divisor");
      reference_refinements = prm.get_integer("Reference refinements");
      history_step          = prm.get_integer("History step");
      repeats   = prm.get_integer("Repeats");
      directory = resolve_scene_path(context.file, prm.get("Directory"));
    });
  }
} // namespace vbe
