#include <vbe/base/input_error.h>
#include <vbe/experiment/compare.h>
#include <vbe/experiment/variant_runs.h>
#include <vbe/io/csv_writer.h>

#include <deal.II/base/mpi.h>

#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <algorithm>
#include <sstream>

#ifndef VBE_SOURCE_DIR
#  define VBE_SOURCE_DIR "."
#endif

namespace vbe
{
  namespace
  {
    using Variant = ComparisonParameters::Variant;

    std::string
    format(const double v)
    {
      if (v < 0)
        return "-";
      std::ostringstream s;
      s << std::setprecision(3) << v;
      return s.str();
    }

    /** What a comparison measured of each run, the reference first. */
    struct Measured
    {
      std::vector<ComparisonRow>       rows;
      std::vector<std::vector<double>> histories; // |g| of the history step

      void
      add(const ComparisonRow &row, const VariantRun &run)
      {
        rows.push_back(row);
        histories.push_back(run.result.history);
      }
    };

    // The scene's variants, then those of --variant (InputError).
    std::vector<Variant>
    read_variants(const Scene                    &base,
                  const std::string              &file,
                  const std::vector<std::string> &extra_variants)
    {
      auto variants = base.comparison.variants;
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
      return variants;
    }

    // Newton at the reference tolerance, dt / divisor, + refinements.
    std::vector<std::string>
    comparison_reference_overrides(const Scene &base)
    {
      const auto &cmp = base.comparison;
      return reference_overrides(cmp.reference_tolerance,
                                 base.time.time_step /
                                   cmp.reference_time_step_divisor,
                                 base.time.minimum_time_step /
                                   cmp.reference_time_step_divisor,
                                 base.mesh.global_refinements +
                                   cmp.reference_refinements);
    }

    // The reference's dt is divisor times smaller: its history is of the
    // step at the same time as the variants'.
    VariantRun
    run_comparison_reference(const Scene  &reference,
                             const Scene  &base,
                             ErrorMeasure &errors,
                             MPI_Comm      comm,
                             const bool    root)
    {
      const auto &cmp = base.comparison;
      if (root)
        std::cout << "vbe compare: reference (Newton, tolerance "
                  << cmp.reference_tolerance << ", dt / "
                  << cmp.reference_time_step_divisor << ", +"
                  << cmp.reference_refinements << " refinements)" << std::endl;
      RunOptions reference_options = errors.options();
      reference_options.history_step =
        cmp.history_step * cmp.reference_time_step_divisor;
      return run_reference(reference, comm, reference_options, errors,
                           "the reference run");
    }

    void
    run_variants(const std::vector<Variant> &variants,
                 const std::vector<Scene>   &scenes,
                 const unsigned int          repeats,
                 const ErrorMeasure         &errors,
                 MPI_Comm                    comm,
                 const bool                  root,
                 Measured                   &measured)
    {
      for (std::size_t v = 0; v < variants.size(); ++v)
        {
          if (root)
            std::cout << "vbe compare: " << variants[v].label << std::endl;
          const VariantRun run = fastest_run(scenes[v], comm, errors.options(),
                                             repeats);
          measured.add(errors.measure(variants[v].label, run), run);
          const ComparisonRow &row = measured.rows.back();
          if (root)
            std::cout << "    "
                      << (row.success ? "ok" : "FAILED: " + row.failure)
                      << ", " << row.wall_seconds << " s" << std::endl;
        }
    }

    double
    iterations_per_step(const ComparisonRow &r)
    {
      return r.converged_steps ? double(r.iterations) / r.converged_steps : 0;
    }

    void
    write_comparison_csv(const std::string                &dir,
                         const std::vector<ComparisonRow> &rows)
    {
      CsvWriter csv(dir + "/comparison.csv",
                    {"label", "success", "converged_steps", "planned_steps",
                     "retries", "wall_seconds", "repeats",
                     "wall_seconds_max", "assembly_seconds",
                     "linear_solve_seconds", "iterations",
                     "iterations_per_step", "linear_iterations",
                     "energy_evaluations", "jacobian_setups", "l2_error",
                     "max_probe_error", "relative_energy_error", "failure"},
                    true);
      for (const auto &r : rows)
        csv.row({r.label, r.success ? "1" : "0",
                 std::to_string(r.converged_steps),
                 std::to_string(r.planned_steps), std::to_string(r.retries),
                 CsvWriter::number(r.wall_seconds),
                 std::to_string(r.repeats),
                 CsvWriter::number(r.wall_seconds_max),
                 CsvWriter::number(r.assembly_seconds),
                 CsvWriter::number(r.linear_seconds),
                 std::to_string(r.iterations),
                 CsvWriter::number(iterations_per_step(r)),
                 std::to_string(r.linear_iterations),
                 std::to_string(r.energy_evaluations),
                 std::to_string(r.jacobian_setups),
                 CsvWriter::number(r.l2_error),
                 CsvWriter::number(r.probe_error),
                 CsvWriter::number(r.energy_error), csv_cell(r.failure)});
    }

    // The last cell of a row: the dt halvings, or why the run failed
    // (its pipes escaped, a Markdown cell holds none).
    std::string
    markdown_note(const ComparisonRow &r)
    {
      std::string md_failure;
      for (const char c : r.failure)
        md_failure += c == '|' ? std::string("\\|") : std::string(1, c);
      return r.success ? (r.retries ? std::to_string(r.retries) +
                                        " dt halvings" :
                                      std::string()) :
                         "failed: " + md_failure;
    }

    // "1.23" or, over repeats, "1.23 (slowest 1.31)".
    std::string
    wall_cell(const ComparisonRow &r)
    {
      return r.repeats > 1 ? format(r.wall_seconds) + " (slowest " +
                               format(r.wall_seconds_max) + ")" :
                             format(r.wall_seconds);
    }

    // What the numbers mean: the reference, the scene's test, the error
    // measures and how far the wall times can be trusted.
    void
    write_markdown_context(std::ostream                     &md,
                           const Scene                      &base,
                           const Scene                      &reference,
                           const std::vector<ComparisonRow> &rows)
    {
      const auto &cmp = base.comparison;
      md << "# Comparison of " << base.file << "\n\n"
         << "Every variant is the scene with its overrides; the scene stops "
            "each step at the "
         << base.nonlinear.convergence_test << " test, tolerance "
         << base.nonlinear.tolerance << " (absolute floor "
         << base.nonlinear.absolute_tolerance << " N).\n\n"
         << "Reference: Newton at tolerance " << cmp.reference_tolerance
         << " (same test), dt " << reference.time.time_step << " s (the "
         << "scene's / " << cmp.reference_time_step_divisor << "), "
         << reference.mesh.global_refinements << " global refinements (the "
         << "scene's + " << cmp.reference_refinements << "), degree "
         << reference.discretization.fe_degree << ".\n\n"
         << "- L2 error (m): mass-weighted RMS of u - u_ref at the end time, "
            "sqrt(int rho |u - u_ref|^2 dV / int rho dV) at the quadrature "
            "points of the scene's mesh; absolute.\n"
         << "- probe error (m): the largest |u - u_ref| at a probe point "
            "over the times both runs have; absolute.\n"
         << "- energy error: |E - E_ref| of the total energy at the end "
            "time over the reference's largest elastic + kinetic energy; "
            "relative.\n";
      double spread = 0;
      for (const auto &r : rows)
        if (r.success && r.repeats > 1 && r.wall_seconds > 0)
          spread = std::max(spread, r.wall_seconds_max / r.wall_seconds - 1);
      if (cmp.repeats > 1)
        md << "- wall s: the fastest of " << cmp.repeats
           << " runs, the slowest in parentheses; the slowest was up to "
           << format(100 * spread) << "% slower than the fastest here.\n\n";
      else
        md << "- wall s: one run each; repeated runs on one machine differ "
              "(set Comparison/Repeats to see by how much): compare times "
              "that differ by more than that.\n\n";
    }

    void
    write_comparison_markdown(const std::string                &dir,
                              const Scene                      &base,
                              const Scene                      &reference,
                              const std::vector<ComparisonRow> &rows)
    {
      std::ofstream md(dir + "/comparison.md");
      write_markdown_context(md, base, reference, rows);
      md << "| variant | steps ok | wall s | assembly s | linear s | "
            "iterations (per step) | linear its | E evals | setups | "
            "L2 error (m) | probe error (m) | energy error | note |\n"
         << "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
      for (const auto &r : rows)
        md << "| " << r.label << " | " << r.converged_steps << "/"
           << r.planned_steps << " | " << wall_cell(r) << " | "
           << format(r.assembly_seconds) << " | "
           << format(r.linear_seconds) << " | " << r.iterations << " ("
           << format(iterations_per_step(r)) << ") | " << r.linear_iterations
           << " | " << r.energy_evaluations << " | " << r.jacobian_setups
           << " | " << format(r.l2_error) << " | " << format(r.probe_error)
           << " | " << format(r.energy_error) << " | " << markdown_note(r)
           << " |\n";
    }

    // The gradient norm per iteration of the history step of each run.
    void
    write_gradient_histories(const std::string &dir, const Measured &measured)
    {
      std::ofstream h(dir + "/comparison_history.csv");
      h << "label,iteration,gradient_norm\n";
      for (std::size_t v = 0; v < measured.rows.size(); ++v)
        for (std::size_t k = 0; k < measured.histories[v].size(); ++k)
          h << measured.rows[v].label << ',' << k << ','
            << std::setprecision(12) << measured.histories[v][k] << '\n';
    }
  } // namespace

  std::vector<ComparisonRow>
  compare_scene(const std::string              &file,
                const std::vector<std::string> &overrides,
                const std::vector<std::string> &extra_variants,
                MPI_Comm                        comm)
  {
    const bool  root     = dealii::Utilities::MPI::this_mpi_process(comm) == 0;
    const Scene base     = Scene::from_file(file, overrides);
    const auto  variants = read_variants(base, file, extra_variants);
    const std::string dir =
      experiment_directory(base.comparison.directory, base, "comparison");

    const auto scene_for = [&](const std::vector<std::string> &extra,
                               const std::string              &label) {
      return experiment_scene(file, overrides, extra,
                              base.output.directory + "/comparison-runs/" +
                                label);
    };

    // Every scene is parsed and checked before anything runs or is written.
    const Scene reference =
      scene_for(comparison_reference_overrides(base), "reference");
    std::vector<Scene> scenes;
    for (const auto &v : variants)
      scenes.push_back(scene_for(v.overrides, v.label));

    ErrorMeasure errors(base, comm);
    errors.options().history_step = base.comparison.history_step;
    Measured         measured;
    const VariantRun ref =
      run_comparison_reference(reference, base, errors, comm, root);
    measured.add(errors.measure("reference", ref), ref);
    run_variants(variants, scenes, base.comparison.repeats, errors, comm,
                 root, measured);

    if (root)
      {
        std::filesystem::create_directories(dir);
        write_comparison_csv(dir, measured.rows);
        write_comparison_markdown(dir, base, reference, measured.rows);
        write_gradient_histories(dir, measured);
        if (!run_plot_script(std::string(VBE_SOURCE_DIR) +
                               "/scripts/plot_comparison.py",
                             dir))
          std::cout << "vbe compare: no plot (see " << dir << "/plot.log)\n";
        std::cout << "vbe compare: " << dir << "/comparison.md\n";
      }
    return measured.rows;
  }
} // namespace vbe
