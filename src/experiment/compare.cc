#include <vbe/experiment/compare.h>
#include <vbe/experiment/variant_runs.h>
#include <vbe/io/csv_writer.h>
#include <vbe/base/input_error.h>

#include <deal.II/base/mpi.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

#ifndef VBE_SOURCE_DIR
#  define VBE_SOURCE_DIR "."
#endif

namespace vbe
{
  namespace
  {
    std::string
    format(const double v)
    {
      if (v < 0)
        return "-";
      std::ostringstream s;
      s << std::setprecision(3) << v;
      return s.str();
    }
  } // namespace

  std::vector<ComparisonRow>
  compare_scene(const std::string              &file,
                const std::vector<std::string> &overrides,
                const std::vector<std::string> &extra_variants,
                MPI_Comm                        comm)
  {
    const bool  root = dealii::Utilities::MPI::this_mpi_process(comm) == 0;
    const Scene base = Scene::from_file(file, overrides);
    auto        variants = base.comparison.variants;
    for (const auto &v : extra_variants)
      {
        try
          {
            variants.push_back(ComparisonParameters::parse_variant(v));
          }
        catch (const std::invalid_argument &e)
          {
            throw InputError(file, "--variant", e.what());
          }
      }
    if (variants.empty())
      throw InputError(file,
                       "Comparison/Variants",
                       "no variants to compare (set Variants or pass "
                       "--variant)");
    const std::string dir = base.comparison.directory.empty() ?
                              base.output.directory + "/comparison" :
                              base.comparison.directory;

    const auto scene_for = [&](const std::vector<std::string> &extra,
                               const std::string              &label) {
      return experiment_scene(file, overrides, extra,
                              base.output.directory + "/comparison-runs/" +
                                label);
    };

    // Every scene is parsed and checked before anything runs or is written.
    const auto &cmp = base.comparison;
    const Scene reference = scene_for(
      reference_overrides(cmp.reference_tolerance,
                          base.time.time_step / cmp.reference_time_step_divisor,
                          base.time.minimum_time_step /
                            cmp.reference_time_step_divisor,
                          base.mesh.global_refinements +
                            cmp.reference_refinements),
      "reference");
    std::vector<Scene> scenes;
    for (const auto &v : variants)
      scenes.push_back(scene_for(v.overrides, v.label));

    ErrorMeasure errors(base, comm);
    RunOptions  &options = errors.options();
    options.history_step = cmp.history_step;

    if (root)
      std::cout << "vbe compare: reference (Newton, tolerance "
                << cmp.reference_tolerance << ", dt / "
                << cmp.reference_time_step_divisor << ", +"
                << cmp.reference_refinements << " refinements)" << std::endl;
    RunOptions reference_options = options;
    reference_options.history_step =
      cmp.history_step * cmp.reference_time_step_divisor;
    const VariantRun ref = run_quietly(reference, comm, reference_options);
    if (!ref.completed)
      throw std::runtime_error("the reference run failed: " +
                               ref.result.failure);
    errors.set_reference(ref);

    std::vector<ComparisonRow>       rows;
    std::vector<std::vector<double>> histories;
    std::vector<std::string>         labels;
    const auto measure = [&](const std::string &label, const VariantRun &run) {
      rows.push_back(errors.measure(label, run));
      histories.push_back(run.result.history);
      labels.push_back(label);
    };

    measure("reference", ref);
    for (std::size_t v = 0; v < variants.size(); ++v)
      {
        if (root)
          std::cout << "vbe compare: " << variants[v].label << std::endl;
        measure(variants[v].label, run_quietly(scenes[v], comm, options));
        if (root)
          std::cout << "    " << (rows.back().success ? "ok" : "FAILED: " +
                                                                rows.back().failure)
                    << ", " << rows.back().wall_seconds << " s" << std::endl;
      }

    if (root)
      {
        std::filesystem::create_directories(dir);
        CsvWriter csv(dir + "/comparison.csv",
                      {"label", "success", "converged_steps", "planned_steps",
                       "retries", "wall_seconds", "assembly_seconds",
                       "linear_solve_seconds", "iterations",
                       "iterations_per_step", "linear_iterations",
                       "energy_evaluations", "jacobian_setups", "l2_error",
                       "max_probe_error", "relative_energy_error", "failure"},
                      true);
        std::ofstream md(dir + "/comparison.md");
        md << "| variant | steps ok | wall s | assembly s | linear s | "
              "iterations (per step) | linear its | E evals | setups | "
              "L2 error (m) | probe error (m) | energy error | note |\n"
           << "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
        for (const auto &r : rows)
          {
            const double per_step =
              r.converged_steps ? double(r.iterations) / r.converged_steps : 0;
            // CSV cells hold no commas; Markdown cells escape their pipes.
            std::string failure = r.failure, md_failure;
            for (char &c : failure)
              if (c == ',')
                c = ';';
            for (const char c : r.failure)
              md_failure += c == '|' ? std::string("\\|") : std::string(1, c);
            csv.row({r.label, r.success ? "1" : "0",
                     std::to_string(r.converged_steps),
                     std::to_string(r.planned_steps), std::to_string(r.retries),
                     CsvWriter::number(r.wall_seconds),
                     CsvWriter::number(r.assembly_seconds),
                     CsvWriter::number(r.linear_seconds),
                     std::to_string(r.iterations), CsvWriter::number(per_step),
                     std::to_string(r.linear_iterations),
                     std::to_string(r.energy_evaluations),
                     std::to_string(r.jacobian_setups),
                     CsvWriter::number(r.l2_error),
                     CsvWriter::number(r.probe_error),
                     CsvWriter::number(r.energy_error), failure});
            md << "| " << r.label << " | " << r.converged_steps << "/"
               << r.planned_steps << " | " << format(r.wall_seconds) << " | "
               << format(r.assembly_seconds) << " | "
               << format(r.linear_seconds) << " | " << r.iterations << " ("
               << format(per_step) << ") | " << r.linear_iterations << " | "
               << r.energy_evaluations << " | " << r.jacobian_setups << " | "
               << format(r.l2_error) << " | " << format(r.probe_error) << " | "
               << format(r.energy_error) << " | "
               << (r.success ? (r.retries ? std::to_string(r.retries) +
                                              " dt halvings" :
                                            std::string()) :
                               "failed: " + md_failure)
               << " |\n";
          }
        {
          std::ofstream h(dir + "/comparison_history.csv");
          h << "label,iteration,gradient_norm\n";
          for (std::size_t v = 0; v < labels.size(); ++v)
            for (std::size_t k = 0; k < histories[v].size(); ++k)
              h << labels[v] << ',' << k << ',' << std::setprecision(12)
                << histories[v][k] << '\n';
        }
        // The plot is a convenience: its absence is reported, not fatal.
        const std::string plot = std::string(VBE_SOURCE_DIR) +
                                 "/scripts/plot_comparison.py";
        const std::string command = "/usr/bin/python3 '" + plot + "' '" + dir +
                                    "' > '" + dir + "/plot.log' 2>&1";
        if (std::system(command.c_str()) != 0)
          std::cout << "vbe compare: no plot (see " << dir << "/plot.log)\n";
        std::cout << "vbe compare: " << dir << "/comparison.md\n";
      }
    return rows;
  }
} // namespace vbe
