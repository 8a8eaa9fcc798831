#include <vbe/experiment/sweep.h>
#include <vbe/io/csv_writer.h>
#include <vbe/base/input_error.h>

#include <deal.II/base/mpi.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <iostream>
#include <limits>
#include <map>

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

    bool
    is_swept(const std::vector<Axis> &axes, const std::string &path)
    {
      return std::any_of(axes.begin(), axes.end(),
                         [&](const Axis &a) { return a.path == path; });
    }

    /** The reference of a sweep and, in words, why it is what it is. */
    struct SweepReference
    {
      Scene       scene;
      std::string description;
      /** Its value of each axis it was made finer along, by path. */
      std::map<std::string, std::string> axis_values;
    };

    // The reference is finer only along the swept axes (time: dt; space:
    // mesh and degree), so that an order fitted along an axis measures
    // that axis's error alone. Its solver tolerance is always the tight
    // one: the solver's error is an error of every grid point.
    template <typename SceneFor>
    SweepReference
    reference_scene(const Scene       &base,
                    const std::string &file,
                    const SceneFor    &scene_for)
    {
      const auto &sweep       = base.sweep;
      const bool  time_swept  = is_swept(sweep.axes, "Time/Time step");
      const bool  space_swept =
        is_swept(sweep.axes, "Mesh/Global refinements") ||
        is_swept(sweep.axes, "Discretization/Finite element degree");
      try
        {
          const unsigned int divisor =
            time_swept ? sweep.reference_time_step_divisor : 1;
          const double dt = extreme_value(sweep.axes, "Time/Time step",
                                          base.time.time_step, true);
          const auto refinements = static_cast<unsigned int>(
            extreme_value(sweep.axes, "Mesh/Global refinements",
                          base.mesh.global_refinements, false) +
            (space_swept ? sweep.reference_refinements : 0));
          const auto degree = static_cast<unsigned int>(
            extreme_value(sweep.axes, "Discretization/Finite element degree",
                          base.discretization.fe_degree, false));
          auto extra = reference_overrides(
            sweep.reference_tolerance, dt / divisor,
            std::min(base.time.minimum_time_step, dt) / divisor,
            refinements);
          extra.push_back("Discretization/Finite element degree=" +
                          std::to_string(degree));
          std::ostringstream why;
          why << "Newton at tolerance " << sweep.reference_tolerance
              << " (the scene's " << base.nonlinear.convergence_test
              << " test), dt " << dt / divisor << " s ("
              << (time_swept ? "the smallest swept dt / " +
                                 std::to_string(divisor) :
                               std::string("the scene's: dt is not swept"))
              << "), " << refinements << " global refinements and degree "
              << degree << " ("
              << (space_swept ? "the finest swept mesh + " +
                                  std::to_string(sweep.reference_refinements) +
                                  " refinements, the highest swept degree" :
                                std::string("the scene's: the mesh and the "
                                            "degree are not swept"))
              << ")";
          std::map<std::string, std::string> values = {
            {"Nonlinear solver/Tolerance",
             exact_text(sweep.reference_tolerance)}};
          if (time_swept)
            values["Time/Time step"] = exact_text(dt / divisor);
          if (space_swept)
            {
              values["Mesh/Global refinements"] = std::to_string(refinements);
              values["Discretization/Finite element degree"] =
                std::to_string(degree);
            }
          return {scene_for(extra, "reference"), why.str(), values};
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

    // Row @p i: the axis values of its grid point (of the reference: its
    // value where it is finer, else "reference"), work, errors and the
    // final probe displacements.
    std::vector<std::string>
    sweep_cells(const std::vector<Axis>                     &axes,
                const std::map<std::string, std::string>     &reference_values,
                const std::vector<std::vector<std::size_t>> &points,
                const SweepRuns                             &sweep_runs,
                const std::size_t                            i,
                const std::size_t                            n_probe_values)
    {
      const auto              &r     = sweep_runs.rows[i];
      std::vector<std::string> cells = {r.label};
      for (std::size_t a = 0; a < axes.size(); ++a)
        if (i > 0)
          cells.push_back(axes[a].values[points[i - 1][a]]);
        else if (reference_values.count(axes[a].path))
          cells.push_back(reference_values.at(axes[a].path));
        else
          cells.push_back("reference");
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
                    const std::map<std::string, std::string>     &reference_values,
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
          sweep_cells(base.sweep.axes, reference_values, points, sweep_runs,
                      i, n_probe_values));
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
    const SweepReference reference = reference_scene(base, file, scene_for);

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
                << reference.description << std::endl;
    SweepRuns        sweep_runs;
    const VariantRun ref = run_reference(reference.scene, comm, errors.options(),
                                         errors, "the sweep's reference run");
    sweep_runs.add(errors.measure("reference", ref), ref);
    run_grid(scenes, labels, errors, sweep.repeats, comm, root, sweep_runs);

    if (root)
      {
        std::filesystem::create_directories(dir);
        write_sweep_csv(dir, base, reference.axis_values, points, sweep_runs);
        // For sweep.md: what the errors are measured against.
        std::ofstream(dir + "/reference.txt") << reference.description << '\n';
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
