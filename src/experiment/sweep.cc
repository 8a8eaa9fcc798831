#include <vbe/experiment/sweep.h>
#include <vbe/io/csv_writer.h>
#include <vbe/base/input_error.h>

#include <deal.II/base/mpi.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <limits>

#ifndef VBE_SOURCE_DIR
#  define VBE_SOURCE_DIR "."
#endif

namespace vbe
{
  namespace
  {
    using Axis = SweepParameters::Axis;

    /** One grid point: the value index on each axis. */
    std::vector<std::vector<std::size_t>>
    grid_points(const std::vector<Axis> &axes)
    {
      std::vector<std::vector<std::size_t>> points(1);
      for (const auto &axis : axes)
        {
          std::vector<std::vector<std::size_t>> next;
          for (const auto &p : points)
            for (std::size_t v = 0; v < axis.values.size(); ++v)
              {
                auto q = p;
                q.push_back(v);
                next.push_back(q);
              }
          points = next;
        }
      return points;
    }

    std::string
    entry_name(const std::string &path)
    {
      return path.substr(path.rfind('/') + 1);
    }

    // A label that is also a folder name: "Time step=0.01 & Tolerance=1e-8"
    // -> "Time_step-0.01_Tolerance-1e-8".
    std::string
    folder_name(const std::string &label)
    {
      std::string out;
      for (const char c : label)
        out += std::isalnum(static_cast<unsigned char>(c)) || c == '.' ||
                   c == '-' ?
                 c :
                 (c == '=' ? '-' : '_');
      return out;
    }

    // The smallest (or largest) value an axis takes, or @p fallback.
    double
    extreme_value(const std::vector<Axis> &axes,
                  const std::string       &path,
                  const double             fallback,
                  const bool               smallest)
    {
      double v = fallback;
      for (const auto &axis : axes)
        if (axis.path == path)
          for (const auto &text : axis.values)
            {
              const double x = std::stod(text);
              v = smallest ? std::min(v, x) : std::max(v, x);
            }
      return v;
    }
  } // namespace

  std::vector<ComparisonRow>
  sweep_scene(const std::string              &file,
              const std::vector<std::string> &overrides,
              MPI_Comm                        comm)
  {
    const bool  root = dealii::Utilities::MPI::this_mpi_process(comm) == 0;
    const Scene base = Scene::from_file(file, overrides);
    const auto &sweep = base.sweep;
    if (sweep.axes.empty())
      throw InputError(file, "Sweep/Axes", "no axes to sweep");
    const std::string dir = sweep.directory.empty() ?
                              base.output.directory + "/sweep" :
                              sweep.directory;

    const auto scene_for = [&](const std::vector<std::string> &extra,
                               const std::string              &label) {
      return experiment_scene(file, overrides, extra,
                              base.output.directory + "/sweep-runs/" +
                                folder_name(label));
    };

    // The reference: finer than every grid point in dt, mesh and degree.
    Scene reference;
    try
      {
        const double dt = extreme_value(sweep.axes, "Time/Time step",
                                        base.time.time_step, true);
        const double refinements =
          extreme_value(sweep.axes, "Mesh/Global refinements",
                        base.mesh.global_refinements, false);
        const double degree =
          extreme_value(sweep.axes, "Discretization/Finite element degree",
                        base.discretization.fe_degree, false);
        const unsigned int divisor = sweep.reference_time_step_divisor;
        auto extra = reference_overrides(
          sweep.reference_tolerance, dt / divisor,
          std::min(base.time.minimum_time_step, dt) / divisor,
          static_cast<unsigned int>(refinements) + sweep.reference_refinements);
        extra.push_back("Discretization/Finite element degree=" +
                        std::to_string(static_cast<unsigned int>(degree)));
        reference = scene_for(extra, "reference");
      }
    catch (const std::invalid_argument &)
      {
        throw InputError(file, "Sweep/Axes",
                         "time step, refinement and degree values must be "
                         "numbers");
      }

    // Every grid scene is parsed and checked before anything runs.
    const auto                            points = grid_points(sweep.axes);
    std::vector<Scene>                    scenes;
    std::vector<std::string>              labels;
    for (const auto &p : points)
      {
        std::vector<std::string> extra;
        std::string              label;
        for (std::size_t a = 0; a < sweep.axes.size(); ++a)
          {
            const auto &axis = sweep.axes[a];
            extra.push_back(axis.path + "=" + axis.values[p[a]]);
            label += (a ? " & " : "") + entry_name(axis.path) + "=" +
                     axis.values[p[a]];
          }
        labels.push_back(label);
        scenes.push_back(scene_for(extra, label));
      }

    ErrorMeasure errors(base, comm);
    if (root)
      std::cout << "vbe sweep: " << scenes.size() << " runs; reference: "
                << "Newton, tolerance " << sweep.reference_tolerance
                << ", dt " << reference.time.time_step << ", "
                << reference.mesh.global_refinements << " refinements, degree "
                << reference.discretization.fe_degree << std::endl;
    const VariantRun ref = run_quietly(reference, comm, errors.options());
    if (!ref.completed)
      throw std::runtime_error("the sweep's reference run failed: " +
                               ref.result.failure);
    errors.set_reference(ref);

    std::vector<ComparisonRow> rows{errors.measure("reference", ref)};
    std::vector<VariantRun>    runs{ref};
    for (std::size_t i = 0; i < scenes.size(); ++i)
      {
        if (root)
          std::cout << "vbe sweep: " << labels[i] << std::flush;
        VariantRun run = run_quietly(scenes[i], comm, errors.options());
        for (unsigned int r = 1; r < sweep.repeats && run.completed; ++r)
          {
            const VariantRun again = run_quietly(scenes[i], comm, errors.options());
            if (again.completed &&
                again.result.wall_seconds < run.result.wall_seconds)
              run = again;
          }
        rows.push_back(errors.measure(labels[i], run));
        runs.push_back(run);
        if (root)
          std::cout << (run.completed ? ": ok, " : ": FAILED, ")
                    << run.result.wall_seconds << " s" << std::endl;
      }

    if (root)
      {
        std::filesystem::create_directories(dir);
        std::vector<std::string> columns = {"label"};
        for (const auto &axis : sweep.axes)
          columns.push_back(axis.path);
        const std::size_t n_probe_values =
          ref.result.probe_displacements.empty() ?
            0 :
            ref.result.probe_displacements.back().size();
        for (const std::string c :
             {"success", "converged_steps", "planned_steps", "retries",
              "wall_seconds", "iterations", "linear_iterations", "l2_error",
              "max_probe_error", "relative_energy_error"})
          columns.push_back(c);
        for (std::size_t k = 0; k < n_probe_values; ++k)
          columns.push_back("probe" + std::to_string(k / base.dimension) +
                            "_u" + "xyz"[k % base.dimension]);
        columns.push_back("failure");
        CsvWriter csv(dir + "/sweep.csv", columns, true);
        for (std::size_t i = 0; i < rows.size(); ++i)
          {
            const auto &r = rows[i];
            std::vector<std::string> cells = {r.label};
            for (std::size_t a = 0; a < sweep.axes.size(); ++a)
              cells.push_back(i == 0 ? "reference" :
                                       sweep.axes[a].values[points[i - 1][a]]);
            std::string failure = r.failure;
            std::replace(failure.begin(), failure.end(), ',', ';');
            for (const auto &v :
                 {std::string(r.success ? "1" : "0"),
                  std::to_string(r.converged_steps),
                  std::to_string(r.planned_steps), std::to_string(r.retries),
                  CsvWriter::number(r.wall_seconds),
                  std::to_string(r.iterations),
                  std::to_string(r.linear_iterations),
                  CsvWriter::number(r.l2_error),
                  CsvWriter::number(r.probe_error),
                  CsvWriter::number(r.energy_error)})
              cells.push_back(v);
            const auto &probes = runs[i].result.probe_displacements;
            for (std::size_t k = 0; k < n_probe_values; ++k)
              cells.push_back(runs[i].completed && !probes.empty() ?
                                CsvWriter::number(probes.back()[k]) :
                                "nan");
            cells.push_back(failure);
            csv.row(cells);
          }
        // The report is a convenience: its absence is reported, not fatal.
        const std::string plot =
          std::string(VBE_SOURCE_DIR) + "/scripts/plot_sweep.py";
        const std::string command = "/usr/bin/python3 '" + plot + "' '" + dir +
                                    "' > '" + dir + "/plot.log' 2>&1";
        if (std::system(command.c_str()) != 0)
          std::cout << "vbe sweep: no report (see " << dir << "/plot.log)\n";
        std::cout << "vbe sweep: " << dir << "/sweep.csv\n";
      }
    return rows;
  }
} // namespace vbe
