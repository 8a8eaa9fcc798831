#include <vbe/experiment/sweep_parameters.h>

#include <deal.II/base/utilities.h>

#include <stdexcept>

namespace vbe
{
  namespace Patterns = dealii::Patterns;

  std::vector<SweepParameters::Axis>
  SweepParameters::parse_axes(const std::string &text)
  {
    std::vector<Axis> axes;
    for (const auto &item : dealii::Utilities::split_string_list(text, ';'))
      {
        const auto equal = item.find('=');
        if (equal == std::string::npos)
          throw std::invalid_argument("'" + item +
                                      "' is not 'Subsection/Entry = v1, v2, ...'");
        Axis axis;
        axis.path   = dealii::Utilities::trim(item.substr(0, equal));
        axis.values = dealii::Utilities::split_string_list(item.substr(equal + 1), ',');
        if (axis.path.empty() || axis.path.find('/') == std::string::npos)
          throw std::invalid_argument("'" + axis.path +
                                      "' is not a Subsection/Entry path");
        if (axis.values.empty())
          throw std::invalid_argument("'" + axis.path + "' has no values");
        for (const auto &a : axes)
          if (a.path == axis.path)
            throw std::invalid_argument("'" + axis.path + "' is swept twice");
        axes.push_back(axis);
      }
    return axes;
  }

  void
  SweepParameters::declare_parameters(dealii::ParameterHandler &prm)
  {
    in_subsection(prm, "Sweep", [&]() {
      prm.declare_entry(
        "Axes",
        "",
        Patterns::Anything(),
        "What `vbe sweep` varies: axes separated by ';', each "
        "'Subsection/Entry = v1, v2, ...' (the paths of --set; values without "
        "commas). Every combination is one run. Example: 'Time/Time step = "
        "0.02, 0.01, 0.005; Nonlinear solver/Tolerance = 1e-4, 1e-8'.");
      prm.declare_entry("Reference tolerance",
                        "1e-11",
                        Patterns::Double(0),
                        "The reference is Newton at this tolerance, ...");
      prm.declare_entry("Reference time step divisor",
                        "4",
                        Patterns::Integer(1, 1024),
                        "... with, when Time/Time step is swept, the "
                        "smallest swept time step divided by this (else the "
                        "scene's time step), ...");
      prm.declare_entry("Reference refinements",
                        "1",
                        Patterns::Integer(0, 4),
                        "... and, when Mesh/Global refinements or the "
                        "degree is swept, on the finest swept mesh refined "
                        "this many more times with the highest swept degree "
                        "(else on the scene's mesh and degree): the "
                        "reference is finer only along the swept axes. "
                        "Errors are measured at the quadrature points of the "
                        "scene's own mesh and at the probes.");
      prm.declare_entry("Repeats",
                        "1",
                        Patterns::Integer(1, 20),
                        "Runs per grid point; the fastest wall time is kept "
                        "(the answers are the same).");
      prm.declare_entry("Directory",
                        "",
                        Patterns::FileName(),
                        "Where sweep.csv, sweep.md and sweep.png go (empty: "
                        "<Output/Directory>/sweep).");
    });
  }

  void
  SweepParameters::parse_parameters(dealii::ParameterHandler &prm,
                                    const ParseContext       &context)
  {
    std::string text;
    in_subsection(prm, "Sweep", [&]() {
      text                        = prm.get("Axes");
      reference_tolerance         = prm.get_double("Reference tolerance");
      reference_time_step_divisor = prm.get_integer("Reference time step divisor");
      reference_refinements       = prm.get_integer("Reference refinements");
      repeats                     = prm.get_integer("Repeats");
      directory = resolve_scene_path(context.file, prm.get("Directory"));
    });
    try
      {
        axes = parse_axes(text);
      }
    catch (const std::invalid_argument &e)
      {
        context.fail("Sweep/Axes", e.what());
      }
  }
} // namespace vbe
