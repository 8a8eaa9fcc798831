#include <vbe/experiment/sweep.h>
#include <vbe/io/csv_writer.h>
#include <vbe/base/input_error.h>

#include <deal.II/base/mpi.h>

#include <algorithm>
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

    // The reference: finer than every grid point in dt, mesh and degree.
    template <typename SceneFor>
    Scene
    reference_scene(const Scene       &base,
                    const std::string &file,
                    const SceneFor    &scene_for)
    {
      const auto &sweep = base.sweep;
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
            static_cast<unsigned int>(refinements) +
              sweep.reference_refinements);
          extra.push_back("Discretization/Finite element degree=" +
                          std::to_string(static_cast<unsigned int>(degree)));
          return scene_for(extra, "reference");
        }
      catch (const std::invalid_argument &)
        {
          throw InputError(file, "Sweep/Axes",
                           "time step, refinement and degree values must be "
                           "numbers");
        }
    }

    /** The --set overrides of grid point @p p. */
    std::vector<std::string>
    point_overrides(const std::vector<Axis>        &axes,
                    const std::vector<std::size_t> &p)
    {
      std::vector<std::string> extra;
      for (std::size_t a = 0; a < axes.size(); ++a)
        extra.push_back(axes[a].path + "=" + axes[a].values[p[a]]);
      return extra;
    }

    /** "Entry=value & ..." of grid point @p p: the label of its run. */
    std::string
    point_label(const std::vector<Axis>        &axes,
                const std::vector<std::size_t> &p)
    {
      std::string label;
      for (std::size_t a = 0; a < axes.size(); ++a)
        label += (a ? " & " : "") + entry_name(axes[a].path) + "=" +
                 axes[a].values[p[a]];
      return label;
    }

    /** The runs of a sweep, the reference first, and their rows. */
    struct SweepRuns
    {
      std::vector<ComparisonRow> rows;
      std::vector<VariantRun>    runs;

      void
      add(const ComparisonRow &row, const VariantRun &run)
      {
        rows.push_back(row);
        runs.push_back(run);
      }
    };

    // The fastest of @p repeats runs of @p scene (fewer if one fails):
    // the wall time of a grid point is its best.
    VariantRun
    fastest_run(const Scene       &scene,
                MPI_Comm           comm,
                const RunOptions  &options,
                const unsigned int repeats)
    {
      VariantRun run = run_quietly(scene, comm, options);
      for (unsigned int r = 1; r < repeats && run.completed; ++r)
        {
          const VariantRun again = run_quietly(scene, comm, options);
          if (again.completed &&
              again.result.wall_seconds < run.result.wall_seconds)
            run = again;
        }
      return run;
    }

    void
    run_grid(const std::vector<Scene>       &scenes,
             const std::vector<std::string> &labels,
             const ErrorMeasure             &errors,
             const unsigned int              repeats,
             MPI_Comm                        comm,
             const bool                      root,
             SweepRuns                      &sweep_runs)
    {
      for (std::size_t i = 0; i < scenes.size(); ++i)
        {
          if (root)
            std::cout << "vbe sweep: " << labels[i] << std::flush;
          const VariantRun run =
            fastest_run(scenes[i], comm, errors.options(), repeats);
          sweep_runs.add(errors.measure(labels[i], run), run);
          if (root)
            std::cout << (run.completed ? ": ok, " : ": FAILED, ")
                      << run.result.wall_seconds << " s" << std::endl;
        }
    }

    std::vector<std::string>
    sweep_columns(const Scene &base, const std::size_t n_probe_values)
    {
      std::vector<std::string> columns = {"label"};
      for (const auto &axis : base.sweep.axes)
        columns.push_back(axis.path);
      for (const std::string c :
           {"success", "converged_steps", "planned_steps", "retries",
            "wall_seconds", "iterations", "linear_iterations", "l2_error",
            "max_probe_error", "relative_energy_error"})
        columns.push_back(c);
      for (std::size_t k = 0; k < n_probe_values; ++k)
        columns.push_back("probe" + std::to_string(k / base.dimension) +
                          "_u" + "xyz"[k % base.dimension]);
      columns.push_back("failure");
      return columns;
    }

    // Row @p i: the axis values of its grid point ("reference" for the
    // reference), work, errors and the final probe displacements.
    std::vector<std::string>
    sweep_cells(const std::vector<Axis>                     &axes,
                const std::vector<std::vector<std::size_t>> &points,
                const SweepRuns                             &sweep_runs,
                const std::size_t                            i,
                const std::size_t                            n_probe_values)
    {
      const auto              &r     = sweep_runs.rows[i];
      std::vector<std::string> cells = {r.label};
      for (std::size_t a = 0; a < axes.size(); ++a)
        cells.push_back(i == 0 ? "reference" :
                                 axes[a].values[points[i - 1][a]]);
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
      const auto &run    = sweep_runs.runs[i];
      const auto &probes = run.result.probe_displacements;
      for (std::size_t k = 0; k < n_probe_values; ++k)
        cells.push_back(run.completed && !probes.empty() ?
                          CsvWriter::number(probes.back()[k]) :
                          "nan");
      cells.push_back(csv_cell(r.failure));
      return cells;
    }

    void
    write_sweep_csv(const std::string                           &dir,
                    const Scene                                 &base,
                    const std::vector<std::vector<std::size_t>> &points,
                    const SweepRuns                             &sweep_runs)
    {
      const auto       &ref = sweep_runs.runs.front();
      const std::size_t n_probe_values =
        ref.result.probe_displacements.empty() ?
          0 :
          ref.result.probe_displacements.back().size();
      CsvWriter csv(dir + "/sweep.csv", sweep_columns(base, n_probe_values),
                    true);
      for (std::size_t i = 0; i < sweep_runs.rows.size(); ++i)
        csv.row(
          sweep_cells(base.sweep.axes, points, sweep_runs, i, n_probe_values));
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
    const std::string dir =
      experiment_directory(sweep.directory, base, "sweep");

    const auto scene_for = [&](const std::vector<std::string> &extra,
                               const std::string              &label) {
      return experiment_scene(file, overrides, extra,
                              base.output.directory + "/sweep-runs/" +
                                folder_name(label));
    };
    const Scene reference = reference_scene(base, file, scene_for);

    // Every grid scene is parsed and checked before anything runs.
    const auto               points = grid_points(sweep.axes);
    std::vector<Scene>       scenes;
    std::vector<std::string> labels;
    for (const auto &p : points)
      {
        labels.push_back(point_label(sweep.axes, p));
        scenes.push_back(
          scene_for(point_overrides(sweep.axes, p), labels.back()));
      }

    ErrorMeasure errors(base, comm);
    if (root)
      std::cout << "vbe sweep: " << scenes.size() << " runs; reference: "
                << "Newton, tolerance " << sweep.reference_tolerance
                << ", dt " << reference.time.time_step << ", "
                << reference.mesh.global_refinements << " refinements, degree "
                << reference.discretization.fe_degree << std::endl;
    SweepRuns        sweep_runs;
    const VariantRun ref = run_reference(reference, comm, errors.options(),
                                         errors, "the sweep's reference run");
    sweep_runs.add(errors.measure("reference", ref), ref);
    run_grid(scenes, labels, errors, sweep.repeats, comm, root, sweep_runs);

    if (root)
      {
        std::filesystem::create_directories(dir);
        write_sweep_csv(dir, base, points, sweep_runs);
        // The report is a convenience: its absence is reported, not fatal.
        if (!run_plot_script(std::string(VBE_SOURCE_DIR) +
                               "/scripts/plot_sweep.py",
                             dir))
          std::cout << "vbe sweep: no report (see " << dir << "/plot.log)\n";
        std::cout << "vbe sweep: " << dir << "/sweep.csv\n";
      }
    return sweep_runs.rows;
  }
} // namespace vbe
