#include <vbe/base/input_error.h>
#include <vbe/experiment/scene_run.h>
#include <vbe/io/contact_surface_writer.h>
#include <vbe/io/output_error.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>

// What a run writes into its output folder: parameters.prm, the frames,
// statistics.csv, probes.csv, body_forces.csv, contact_forces.csv and the
// iteration log.

namespace vbe
{
  namespace
  {
    std::vector<std::string>
    statistics_columns()
    {
      return {"step", "time", "dt", "newton_iterations", "linear_iterations",
              "retries", "gradient_norm", "max_step_over_dt", "elastic_energy",
              "kinetic_energy", "gravitational_energy", "load_energy",
              "barrier_energy", "total_energy", "min_distance", "contact_force",
              "potential_start", "potential_predictor", "potential_final",
              "min_J", "exact_l2_error", "converged", "energy_evaluations",
              "hessian_evaluations", "projected_fallbacks",
              "regularized_fallbacks", "gradient_fallbacks",
              "feasibility_cuts", "wall_seconds", "momentum_x",
              "momentum_y", "momentum_z", "negative_eigenvalues",
              "smallest_eigenvalue", "saddle_escapes", "error_estimate",
              "rejections", "integrator_fallback"};
    }

    std::vector<std::string>
    statistics_cells(const StepStatistics &s)
    {
      using N = CsvWriter;
      return {std::to_string(s.step), N::number(s.time), N::number(s.time_step),
              std::to_string(s.newton_iterations),
              std::to_string(s.linear_iterations), std::to_string(s.retries),
              N::number(s.gradient_norm), N::number(s.max_step_over_dt),
              N::number(s.elastic_energy), N::number(s.kinetic_energy),
              N::number(s.gravitational_energy), N::number(s.load_energy),
              N::number(s.barrier_energy), N::number(s.total_energy),
              N::number(s.min_distance), N::number(s.contact_force),
              N::number(s.potential_start), N::number(s.potential_predictor),
              N::number(s.potential_final), N::number(s.min_J),
              N::number(s.exact_l2_error),
              s.converged ? "1" : "0", std::to_string(s.energy_evaluations),
              std::to_string(s.hessian_evaluations),
              std::to_string(s.projected_fallbacks),
              std::to_string(s.regularized_fallbacks),
              std::to_string(s.gradient_fallbacks),
              std::to_string(s.feasibility_cuts), N::number(s.wall_seconds),
              N::number(s.momentum[0]), N::number(s.momentum[1]),
              N::number(s.momentum[2]), std::to_string(s.negative_eigenvalues),
              // 0 where not computed (every cell stays a number)
              N::number(std::isnan(s.smallest_eigenvalue) ?
                          0.0 :
                          s.smallest_eigenvalue),
              std::to_string(s.saddle_escapes),
              N::number(std::isnan(s.error_estimate) ? 0.0 : s.error_estimate),
              std::to_string(s.rejections),
              s.integrator_fallback ? "1" : "0"};
    }
  } // namespace

  // An unwritable or full output folder is bad input, found before
  // the first step; every rank reaches the same verdict.
  template <int dim>
  void
  SceneRun<dim>::prepare_output_directory()
  {
    std::string failure;
    if (root)
      try
        {
          std::filesystem::create_directories(dir);
          remove_later_outputs(resumed ? resumed->state.step : 0, !resumed);
          write_whole_file(dir + "/parameters.prm",
                           [&](std::ostream &out) { out << scene.text; });
        }
      catch (const std::exception &e)
        {
          failure = e.what();
        }
    failure = failure_on_any_rank(failure, comm, "rank 0 cannot write there");
    if (!failure.empty())
      throw InputError(scene.file, "Output/Directory", failure);
  }

  // A fresh run removes a previous run's frames and checkpoints; a
  // resumed one those after its checkpoint (of the run it continues).
  template <int dim>
  void
  SceneRun<dim>::remove_later_outputs(const unsigned int after_step,
                                      const bool         fresh)
  {
    namespace fs = std::filesystem;
    // The step of "solution-12345..." or "checkpoint-012345...".
    const auto step_of = [](const std::string &name, const std::string &prefix) {
      return std::strtoull(name.c_str() + prefix.size(), nullptr, 10);
    };
    for (const auto &entry : fs::directory_iterator(dir))
      {
        const std::string name = entry.path().filename().string();
        for (const std::string prefix : {"solution-", "contact_surface-"})
          if (name.rfind(prefix, 0) == 0 &&
              (fresh || step_of(name, prefix) > after_step))
            fs::remove(entry.path());
      }
    // A previous scene's per-body forces, which this scene may not write,
    // and series index, which may be of the other format.
    if (fresh)
      for (const char *name : {"body_forces.csv", "contact_forces.csv",
                               "solution.pvd", "solution.xdmf"})
        fs::remove(fs::path(dir) / name);
    const fs::path checkpoints = checkpoint_folder(dir);
    if (fresh)
      fs::remove_all(checkpoints);
    else if (fs::is_directory(checkpoints))
      for (const auto &entry : fs::directory_iterator(checkpoints))
        {
          const std::string name = entry.path().filename().string();
          if (name.find(".partial") != std::string::npos ||
              step_of(name, "checkpoint-") > after_step)
            fs::remove_all(entry.path());
        }
  }

  template <int dim>
  void
  SceneRun<dim>::open_outputs()
  {
    writer = std::make_unique<SolutionWriter<dim>>(dir, sim.disc,
                                                   *sim.elastic,
                                                   scene.output.format);
    std::vector<std::string> probe_columns = {"step", "time", "probe"};
    for (unsigned int d = 0; d < dim; ++d)
      probe_columns.push_back(std::string("u") + "xyz"[d]);
    const std::vector<std::string> iteration_columns = {
      "step", "attempt", "iteration", "energy", "gradient_norm",
      "step_length", "max_step", "linear_iterations", "direction",
      "energy_noise", "negative_pivots"};
    // A resumed run continues each file after its checkpoint's rows.
    const auto open = [&](const std::string              &name,
                          const std::vector<std::string> &columns) {
      const std::string path = dir + "/" + name;
      if (!resumed)
        return CsvWriter(path, columns, root);
      for (const auto &[file, bytes] : resumed->state.csv_bytes)
        if (file == name)
          return CsvWriter::resume(path, columns.size(), root, bytes);
      throw OutputError("the checkpoint has no rows of " + path);
    };
    statistics = open("statistics.csv", statistics_columns());
    probes     = open("probes.csv", probe_columns);
    if (!scene.nonlinear.iteration_log.empty())
      iterations = open(scene.nonlinear.iteration_log, iteration_columns);
    if (sim.surface_contact)
      {
        std::vector<std::string> force_columns = {"step", "time", "body"};
        for (unsigned int d = 0; d < dim; ++d)
          force_columns.push_back(std::string("f") + "xyz"[d]);
        for (unsigned int d = 0; sim.surface_friction && d < dim; ++d)
          force_columns.push_back(std::string("friction_f") + "xyz"[d]);
        for (unsigned int d = 0; sim.contact && d < dim; ++d)
          force_columns.push_back(std::string("obstacle_f") + "xyz"[d]);
        for (unsigned int d = 0; sim.inertia && d < dim; ++d)
          force_columns.push_back(std::string("p") + "xyz"[d]);
        body_forces = open("body_forces.csv", force_columns);
      }
    if (sim.contact_forces)
      {
        std::vector<std::string> columns = {"step", "time", "contact"};
        for (unsigned int d = 0; d < dim; ++d)
          columns.push_back(std::string("f") + "xyz"[d]);
        for (unsigned int d = 0; sim.contact_forces->with_friction() && d < dim;
             ++d)
          columns.push_back(std::string("friction_f") + "xyz"[d]);
        columns.push_back("active_contacts");
        columns.push_back("max_pressure");
        contact_forces = open("contact_forces.csv", columns);
        writer->add_field_source(
          [this](const VectorType &u) { return contact_fields(u); });
      }
  }

  // Per obstacle and per ordered body pair: the barrier's and the
  // friction's resultant, the active contacts and the largest pressure.
  template <int dim>
  void
  SceneRun<dim>::record_contact_forces(const StepStatistics &row)
  {
    const auto state =
      sim.contact_forces->measure(integrator->displacement());
    const bool friction = sim.contact_forces->with_friction();
    for (const auto &r : state.resultants)
      {
        std::vector<std::string> cells = {std::to_string(row.step),
                                          CsvWriter::number(row.time),
                                          r.label};
        for (unsigned int d = 0; d < dim; ++d)
          cells.push_back(CsvWriter::number(r.normal[d]));
        for (unsigned int d = 0; friction && d < dim; ++d)
          cells.push_back(CsvWriter::number(r.friction[d]));
        cells.push_back(std::to_string(r.active));
        cells.push_back(CsvWriter::number(r.max_pressure));
        contact_forces.row(cells);
      }
  }

  template <int dim>
  std::vector<typename SolutionWriter<dim>::ExtraField>
  SceneRun<dim>::contact_fields(const VectorType &u) const
  {
    auto state = sim.contact_forces->measure(u);
    std::vector<typename SolutionWriter<dim>::ExtraField> fields(2);
    fields[0] = {"contact_force", std::move(state.barrier), false};
    fields[1] = {"contact_pressure", std::move(state.pressure), true};
    if (sim.contact_forces->with_friction())
      fields.push_back({"friction_force", std::move(state.friction), false});
    return fields;
  }

  // Per body: the resultant from the other bodies (the surface term, and
  // their friction) and from the obstacles, and its momentum.
  template <int dim>
  void
  SceneRun<dim>::record_body_forces(const StepStatistics &row)
  {
    const auto forces =
      sim.body_forces(integrator->displacement(), integrator->velocity());
    for (std::size_t b = 0; b < forces.surface.size(); ++b)
      {
        std::vector<std::string> cells = {std::to_string(row.step),
                                          CsvWriter::number(row.time),
                                          std::to_string(b)};
        for (const auto *values :
             {&forces.surface, &forces.friction, &forces.obstacles,
              &forces.momentum})
          if (!values->empty())
            for (unsigned int d = 0; d < dim; ++d)
              cells.push_back(CsvWriter::number((*values)[b][d]));
        body_forces.row(cells);
      }
  }

  // The contact surface as the contact term sees it, next to each frame
  // (collective: the positions are gathered; rank 0 writes).
  template <int dim>
  void
  SceneRun<dim>::write_surface(const unsigned int step_number)
  {
    const auto x = sim.surface_contact->positions(integrator->displacement());
    std::string failure;
    if (root)
      try
        {
          write_contact_surface(sim.surface_contact->surface(), x,
                                dir + "/contact_surface-" +
                                  dealii::Utilities::int_to_string(step_number, 5) +
                                  ".vtp");
        }
      catch (const std::exception &e)
        {
          failure = e.what();
        }
    failure = failure_on_any_rank(failure, comm, "rank 0 could not write");
    if (!failure.empty())
      throw OutputError(failure);
  }

  // One row of statistics.csv and of probes.csv per accepted state.
  template <int dim>
  void
  SceneRun<dim>::record(const StepStatistics &row)
  {
    if (options.keep_steps)
      result.steps.push_back(row);
    statistics.row(statistics_cells(row));
    const auto          values = sim.probes.evaluate(integrator->displacement());
    std::vector<double> flat;
    for (std::size_t k = 0; k < values.size(); ++k)
      {
        std::vector<std::string> cells = {std::to_string(row.step),
                                          CsvWriter::number(row.time),
                                          std::to_string(k)};
        for (unsigned int d = 0; d < dim; ++d)
          {
            cells.push_back(CsvWriter::number(values[k][d]));
            flat.push_back(values[k][d]);
          }
        probes.row(cells);
      }
    last_probe_time = row.time;
    last_probe_values = flat;
    if (options.keep_steps)
      result.probe_displacements.push_back(flat);
    if (sim.surface_contact)
      record_body_forces(row);
    if (sim.contact_forces)
      {
        dealii::TimerOutput::Scope scope(timer, "contact forces");
        record_contact_forces(row);
      }
    check_outputs();
  }

  template <int dim>
  void
  SceneRun<dim>::record_initial_state()
  {
    StepStatistics initial;
    sim.measure(integrator->displacement(), integrator->velocity(), initial);
    initial.wall_seconds = elapsed();
    record(initial);
    {
      dealii::TimerOutput::Scope scope(timer, "output");
      writer->write(0, 0.0, integrator->displacement(),
                    integrator->velocity());
      if (sim.surface_contact)
        write_surface(0);
    }
    print_header();
  }

  template <int dim>
  void
  SceneRun<dim>::log_iterations(const StepReport &report)
  {
    const auto log_attempt = [&](const MinimizerReport &attempt,
                                 const unsigned int     k) {
      for (const auto &it : attempt.history)
        iterations.row(
          {std::to_string(step + 1), std::to_string(k),
           std::to_string(it.iteration), CsvWriter::number(it.energy),
           CsvWriter::number(it.gradient_norm),
           CsvWriter::number(it.step_length),
           CsvWriter::number(it.max_step),
           std::to_string(it.linear_iterations), it.direction,
           CsvWriter::number(it.energy_noise),
           std::to_string(it.negative_pivots)});
    };
    for (unsigned int k = 0; k < report.failed_attempts.size(); ++k)
      log_attempt(report.failed_attempts[k], k);
    log_attempt(report.minimizer, report.failed_attempts.size());
  }

  // Stops every rank together when a CSV row could not be written.
  template <int dim>
  void
  SceneRun<dim>::check_outputs()
  {
    std::string failure;
    for (const CsvWriter *csv : {&statistics, &probes, &iterations,
                                 &body_forces, &contact_forces})
      if (!csv->good())
        failure = "cannot write " + csv->path() +
                  " (disk full or directory not writable)";
    failure = failure_on_any_rank(failure, comm,
                                  "rank 0 could not write a CSV row");
    if (!failure.empty())
      throw OutputError(failure);
  }

  template void SceneRun<2>::prepare_output_directory();
  template void SceneRun<2>::remove_later_outputs(unsigned int, bool);
  template void SceneRun<2>::open_outputs();
  template void SceneRun<2>::record(const StepStatistics &);
  template void SceneRun<2>::record_body_forces(const StepStatistics &);
  template void SceneRun<2>::record_contact_forces(const StepStatistics &);
  template void SceneRun<2>::record_initial_state();
  template void SceneRun<2>::log_iterations(const StepReport &);
  template void SceneRun<2>::check_outputs();
  template void SceneRun<3>::prepare_output_directory();
  template void SceneRun<3>::remove_later_outputs(unsigned int, bool);
  template void SceneRun<3>::open_outputs();
  template void SceneRun<3>::record(const StepStatistics &);
  template void SceneRun<3>::record_body_forces(const StepStatistics &);
  template void SceneRun<3>::record_contact_forces(const StepStatistics &);
  template void SceneRun<3>::record_initial_state();
  template void SceneRun<3>::log_iterations(const StepReport &);
  template void SceneRun<3>::check_outputs();
} // namespace vbe
