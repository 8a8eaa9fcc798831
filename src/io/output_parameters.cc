#include <vbe/io/output_parameters.h>

#include <deal.II/base/utilities.h>

namespace vbe
{
  namespace Patterns = dealii::Patterns;

  void
  OutputParameters::declare_parameters(dealii::ParameterHandler &prm)
  {
    in_subsection(prm, "Output", [&]() {
      prm.declare_entry("Directory",
                        "output",
                        Patterns::DirectoryName(),
                        "Output folder (relative to the working directory).");
      prm.declare_entry("Interval",
                        "1",
                        Patterns::Integer(0),
                        "Write a VTU every n-th step (0: only the first and "
                        "last).");
      prm.declare_entry("Probe points",
                        "",
                        Patterns::Anything(),
                        "Reference points whose displacement goes to "
                        "probes.csv: points separated by ';', coordinates by "
                        "','.");
      prm.declare_entry("Quiet",
                        "false",
                        Patterns::Bool(),
                        "No per-step screen output and no timing summary.");
    });
  }

  void
  OutputParameters::parse_parameters(dealii::ParameterHandler &prm,
                                     const ParseContext       &context)
  {
    std::string points;
    in_subsection(prm, "Output", [&]() {
      directory = prm.get("Directory");
      interval  = prm.get_integer("Interval");
      quiet     = prm.get_bool("Quiet");
      points    = prm.get("Probe points");
    });
    probe_points.clear();
    for (const auto &p : dealii::Utilities::split_string_list(points, ';'))
      {
        std::vector<double> coordinates;
        try
          {
            coordinates = parse_doubles(p);
          }
        catch (const std::exception &)
          {
            context.fail("Output/Probe points",
                         "'" + p + "' is not a list of numbers");
          }
        if (coordinates.size() != context.dimension)
          context.fail("Output/Probe points",
                       "point '" + p + "' needs " +
                         std::to_string(context.dimension) + " coordinates");
        probe_points.push_back(coordinates);
      }
    if (directory.empty())
      context.fail("Output/Directory", "is empty");
  }
} // namespace vbe
