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
                        "Output folder; a relative path is relative to the scene "
                        "file's folder, like every path of a scene.");
      prm.declare_entry("Interval",
                        "1",
                        Patterns::Integer(0),
                        "Write a VTU every n-th step (0: only the first and "
                        "last).");
      prm.declare_entry("Time interval",
                        "0",
                        Patterns::Double(0),
                        "If > 0: write a VTU at every multiple of this "
                        "simulated time (s), on which steps then end "
                        "exactly, instead of every 'Interval'-th step.");
      prm.declare_entry("Probe points",
                        "",
                        Patterns::Anything(),
                        "Reference points whose displacement goes to "
                        "probes.csv: points separated by ';', coordinates by "
                        "','.");
      prm.declare_entry(
        "Exact displacement",
        "",
        Patterns::Anything(),
        "A known solution u(x, t): dim expressions separated by ';' in x, "
        "y[, z] and t (e.g. a manufactured solution, with the body force and "
        "boundary values that make it one). statistics.csv then reports "
        "exact_l2_error = ||u_h - u||_L2 over the reference body at each "
        "step (m^(1 + dim/2)); empty: the column is -1.");
      prm.declare_entry("Checkpoint interval",
                        "0",
                        Patterns::Integer(0),
                        "Write a checkpoint every n-th step (0: never) into "
                        "checkpoints/ of the output folder; the newest two "
                        "are kept. 'vbe run FILE.prm --resume DIR' continues "
                        "from the newest (DIR: the output folder) or from a "
                        "given checkpoint folder, with the same scene and "
                        "number of ranks. A stop by SIGINT or SIGTERM always "
                        "writes one.");
      prm.declare_entry("Checkpoint wall interval",
                        "0",
                        Patterns::Double(0),
                        "Also write a checkpoint after the step during which "
                        "this many seconds of wall time have passed since "
                        "the last one (0: never). Which steps these are "
                        "depends on the machine's speed.");
      prm.declare_entry(
        "Format",
        "vtu",
        Patterns::Selection("vtu|xdmf"),
        "File format of the frames. vtu: solution-NNNNN.vtu (under MPI one "
        "piece per rank and a .pvtu) and the series solution.pvd. xdmf: one "
        "HDF5 file solution-NNNNN.h5 per frame, written by all ranks "
        "together, and the series solution.xdmf (ParaView: 'XDMF Reader'); "
        "the same fields and points, fewer files for large runs.");
      prm.declare_entry(
        "Progress interval",
        "5",
        Patterns::Double(0),
        "Seconds of wall time between progress reports (simulated time, "
        "steps per second, estimated wall time to the end), the first after "
        "one interval: on a terminal one line, rewritten in place below "
        "the steps; otherwise (a log) a plain line every 6 intervals (30 s "
        "by default), as a log keeps every line. Only if the run is not "
        "'Quiet'. 0: none.");
      prm.declare_entry("Quiet",
                        "false",
                        Patterns::Bool(),
                        "No per-step screen output, no progress line and no "
                        "timing summary.");
    });
  }

  void
  OutputParameters::parse_parameters(dealii::ParameterHandler &prm,
                                     const ParseContext       &context)
  {
    std::string points;
    in_subsection(prm, "Output", [&]() {
      directory = resolve_scene_path(context.file, prm.get("Directory"));
      interval  = prm.get_integer("Interval");
      time_interval = prm.get_double("Time interval");
      quiet     = prm.get_bool("Quiet");
      format    = prm.get("Format");
      progress_interval = prm.get_double("Progress interval");
      checkpoint_interval      = prm.get_integer("Checkpoint interval");
      checkpoint_wall_interval = prm.get_double("Checkpoint wall interval");
      points    = prm.get("Probe points");
      exact_displacement = prm.get("Exact displacement");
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

  void
  OutputParameters::check_expressions(const ParseContext &context) const
  {
    if (!exact_displacement.empty())
      vbe::check_expressions(context, "Output/Exact displacement",
                             exact_displacement, context.space_time_variables());
  }
} // namespace vbe
