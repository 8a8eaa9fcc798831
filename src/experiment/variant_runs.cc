#include <vbe/experiment/variant_runs.h>
#include <vbe/fem/discretization.h>

#include <deal.II/base/mpi.h>
#include <deal.II/fe/fe_values.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

namespace vbe
{
  namespace
  {
    /** Quadrature points of the scene's mesh owned here, with rho JxW. */
    template <int dim>
    void
    mass_sample_points(const Scene         &scene,
                       MPI_Comm             comm,
                       std::vector<double> &points,
                       std::vector<double> &weights)
    {
      const Discretization<dim> disc(discretization_settings(scene), comm);
      dealii::FEValues<dim> fe_values(disc.mapping, disc.fe, disc.quadrature,
                                      dealii::update_quadrature_points |
                                        dealii::update_JxW_values);
      for (const auto &cell : disc.dof_handler.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            fe_values.reinit(cell);
            const double rho =
              scene.material(cell->material_id()).constants.density;
            for (const unsigned int q : fe_values.quadrature_point_indices())
              {
                for (unsigned int d = 0; d < dim; ++d)
                  points.push_back(fe_values.quadrature_point(q)[d]);
                weights.push_back(rho * fe_values.JxW(q));
              }
          }
    }
  } // namespace

  std::string
  exact_text(const double v)
  {
    char buffer[32];
    std::snprintf(buffer, sizeof(buffer), "%.17g", v);
    return buffer;
  }

  Scene
  experiment_scene(const std::string              &file,
                   const std::vector<std::string> &overrides,
                   const std::vector<std::string> &extra,
                   const std::string              &output_directory)
  {
    std::vector<std::string> all = overrides;
    all.insert(all.end(), extra.begin(), extra.end());
    all.push_back("Output/Directory=" + output_directory);
    all.push_back("Output/Quiet=true");
    all.push_back("Output/Interval=0");
    return Scene::from_file(file, all);
  }

  std::vector<std::string>
  reference_overrides(const double       tolerance,
                      const double       time_step,
                      const double       minimum_time_step,
                      const unsigned int refinements)
  {
    return {"Nonlinear solver/Backend=newton",
            "Nonlinear solver/Iteration budget=0",
            "Nonlinear solver/Tolerance=" + exact_text(tolerance),
            "Time/Time step=" + exact_text(time_step),
            "Time/Minimum time step=" + exact_text(minimum_time_step),
            "Mesh/Global refinements=" + std::to_string(refinements)};
  }

  VariantRun
  run_quietly(const Scene &scene, MPI_Comm comm, const RunOptions &options)
  {
    VariantRun run;
    RunOptions quiet     = options;
    quiet.announce_output = false;
    try
      {
        run.result    = run_scene(scene, comm, quiet);
        run.completed = run.result.success;
        run.slowest_wall_seconds = run.result.wall_seconds;
      }
    catch (const std::exception &e)
      {
        run.result.success = false;
        run.result.failure = e.what();
      }
    return run;
  }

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
        if (!again.completed)
          break;
        ++run.repeats;
        const double slowest =
          std::max(run.slowest_wall_seconds, again.result.wall_seconds);
        if (again.result.wall_seconds < run.result.wall_seconds)
          run.result = again.result;
        run.slowest_wall_seconds = slowest;
      }
    return run;
  }

  VariantRun
  run_reference(const Scene       &reference,
                MPI_Comm           comm,
                const RunOptions  &options,
                ErrorMeasure      &errors,
                const std::string &what)
  {
    const VariantRun run = run_quietly(reference, comm, options);
    if (!run.completed)
      throw std::runtime_error(what + " failed: " + run.result.failure);
    errors.set_reference(run);
    return run;
  }

  std::string
  experiment_directory(const std::string &directory,
                       const Scene       &base,
                       const std::string &name)
  {
    return directory.empty() ? base.output.directory + "/" + name : directory;
  }

  std::string
  csv_cell(std::string text)
  {
    std::replace(text.begin(), text.end(), ',', ';');
    return text;
  }

  bool
  run_plot_script(const std::string &script, const std::string &directory)
  {
    const std::string command = "/usr/bin/python3 '" + script + "' '" +
                                directory + "' > '" + directory +
                                "/plot.log' 2>&1";
    return std::system(command.c_str()) == 0;
  }

  ErrorMeasure::ErrorMeasure(const Scene &base, MPI_Comm comm_)
    : comm(comm_)
    , dim(base.dimension)
    , end_time(base.time.end_time)
  {
    if (dim == 2)
      mass_sample_points<2>(base, comm, run_options.sample_points, weights);
    else
      mass_sample_points<3>(base, comm, run_options.sample_points, weights);
    for (const double w : weights)
      weight_sum += w;
    weight_sum = dealii::Utilities::MPI::sum(weight_sum, comm);
  }

  void
  ErrorMeasure::set_reference(const VariantRun &reference_)
  {
    reference = reference_;
    // Energy scale of the reference: the largest elastic + kinetic energy.
    energy_scale = 0;
    for (const auto &s : reference.result.steps)
      energy_scale = std::max(energy_scale, s.elastic_energy + s.kinetic_energy);
    energy_scale = std::max(energy_scale, 1e-300);
  }

  ComparisonRow
  ErrorMeasure::measure(const std::string &label, const VariantRun &run) const
  {
    ComparisonRow row;
    row.label         = label;
    row.success       = run.completed;
    row.failure       = run.result.failure;
    row.planned_steps = run.result.planned_steps;
    row.converged_steps =
      run.result.steps.empty() ? 0 : run.result.steps.size() - 1;
    row.wall_seconds     = run.result.wall_seconds;
    row.repeats          = run.repeats;
    row.wall_seconds_max = run.slowest_wall_seconds;
    const auto &sections = run.result.section_seconds;
    if (sections.count("assembly"))
      row.assembly_seconds = sections.at("assembly");
    for (const char *section : {"linear setup", "linear solve"})
      if (sections.count(section))
        row.linear_seconds += sections.at(section);
    for (const auto &s : run.result.steps)
      {
        row.iterations += s.newton_iterations + s.failed_iterations;
        row.linear_iterations += s.linear_iterations;
        row.energy_evaluations += s.energy_evaluations;
        row.jacobian_setups += s.hessian_evaluations;
        row.retries += s.retries;
      }
    row.iterations += run.result.failed_step_iterations;
    row.energy_evaluations += run.result.failed_step_energy_evaluations;
    row.jacobian_setups += run.result.failed_step_hessian_evaluations;

    // Probe error at the times both runs have after t = 0 (where they
    // agree by construction).
    const auto &rs          = reference.result.steps;
    double      probe_error = -1;
    std::size_t j           = 0;
    for (std::size_t i = 1; i < run.result.steps.size(); ++i)
      {
        const double t = run.result.steps[i].time;
        while (j < rs.size() && rs[j].time < t - 1e-9 * end_time)
          ++j;
        if (j < rs.size() && std::abs(rs[j].time - t) <= 1e-9 * end_time)
          {
            const auto &a = run.result.probe_displacements[i];
            const auto &b = reference.result.probe_displacements[j];
            for (std::size_t k = 0; k < a.size(); k += dim)
              {
                double d2 = 0;
                for (unsigned int d = 0; d < dim; ++d)
                  d2 += (a[k + d] - b[k + d]) * (a[k + d] - b[k + d]);
                probe_error = std::max(probe_error, std::sqrt(d2));
              }
          }
      }
    row.probe_error = probe_error;
    if (run.completed)
      {
        double local = 0;
        for (std::size_t q = 0; q < weights.size(); ++q)
          for (unsigned int d = 0; d < dim; ++d)
            {
              const double e = run.result.samples[q * dim + d] -
                               reference.result.samples[q * dim + d];
              local += weights[q] * e * e;
            }
        row.l2_error =
          std::sqrt(dealii::Utilities::MPI::sum(local, comm) / weight_sum);
        row.energy_error =
          std::abs(run.result.steps.back().total_energy - rs.back().total_energy) /
          energy_scale;
      }
    return row;
  }
} // namespace vbe
