#include <vbe/experiment/scene_run.h>
#include <vbe/experiment/scene_summary.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/multithread_info.h>

#include <fstream>
#include <iomanip>

// What a run reports on screen: the header, a line per step, the timings
// and the outcome at the end.

namespace vbe
{
  template <int dim>
  void
  SceneRun<dim>::print_header()
  {
    if (resumed)
      out << "vbe: resumed from " << resumed->folder << " (step " << step
          << ", t = " << integrator->time() << ")\n";
    out << "vbe: " << scene.file << ", " << dim << "D, "
        << sim.disc.triangulation.n_global_active_cells() << " cells, "
        << sim.disc.dof_handler.n_dofs() << " dofs, "
        << dealii::Utilities::MPI::n_mpi_processes(comm) << " rank(s) x "
        << dealii::MultithreadInfo::n_threads() << " thread(s), linear solver "
        << (matrix_free_newton ?
              "cg+matrix-free pmg" +
                (matrix_free_mesh_levels > 0 ?
                   " (" + std::to_string(matrix_free_mesh_levels) +
                     " coarser mesh levels)" :
                   std::string()) :
            linear.solver == "cg" || linear.solver == "gmres" ?
                                 linear.solver + "+" + linear.preconditioner :
                                 linear.solver)
        << (scene.linear.solver == "auto" ? " (auto)" : "") << "\n";
    // KLU gathers the matrix on rank 0: more ranks only add transfers.
    if (linear.solver == "klu" &&
        dealii::Utilities::MPI::n_mpi_processes(comm) > 1)
      out << "vbe: note: KLU factorizes on one rank, so its solves do not "
             "get faster with more ranks (Linear solver/Solver = mumps or "
             "cg do; README, 'Using the whole machine')\n";
    out << "vbe: " << mesh_line(sim.disc) << "\n";
    out << "vbe: the scene models\n";
    for (const std::string &line : energy_term_lines(scene))
      out << "       " << line << '\n';
    out << " step       time         dt  its  lin        |grad|"
           "        energy    min J  wall s\n";
  }

  template <int dim>
  void
  SceneRun<dim>::print_step(const StepStatistics &row)
  {
    out << std::setw(5) << step << std::scientific << std::setprecision(3)
        << std::setw(11) << row.time << std::setw(11) << row.time_step
        << std::setw(5) << row.newton_iterations << std::setw(5)
        << row.linear_iterations << std::setw(14) << row.gradient_norm
        << std::setw(14) << row.total_energy << std::fixed
        << std::setprecision(3) << std::setw(9) << row.min_J
        << std::setprecision(2) << std::setw(8) << row.wall_seconds
        << '\n';
  }

  template <int dim>
  void
  SceneRun<dim>::report_end()
  {
    timer.print_summary();
    if (root)
      std::ofstream(dir + "/timings.txt") << timing_text.str();
    out << timing_text.str();
    if (!result.success)
      out << "vbe: " << result.failure << '\n';
    print_final_probes();
    // Even a quiet run says where its output went (an experiment's runs
    // do not: the experiment reports its own folder).
    if (root && options.announce_output)
      std::cout << "vbe: output in " << dir
                << "/ (open solution."
                << (scene.output.format == "xdmf" ? "xdmf" : "pvd")
                << " in ParaView)\n";
  }

  // The answer most scenes are run for, without opening probes.csv.
  template <int dim>
  void
  SceneRun<dim>::print_final_probes()
  {
    const auto &points = scene.output.probe_points;
    for (std::size_t k = 0; k * dim < last_probe_values.size(); ++k)
      {
        out << std::defaultfloat << std::setprecision(6) << "vbe: probe "
            << k << " (";
        for (unsigned int d = 0; d < dim; ++d)
          out << (d ? ", " : "") << points[k][d];
        out << "): u = (";
        for (unsigned int d = 0; d < dim; ++d)
          out << (d ? ", " : "") << last_probe_values[k * dim + d];
        out << ") m at t = " << last_probe_time << '\n';
      }
  }

  template void SceneRun<2>::print_header();
  template void SceneRun<2>::print_step(const StepStatistics &);
  template void SceneRun<2>::report_end();
  template void SceneRun<2>::print_final_probes();
  template void SceneRun<3>::print_header();
  template void SceneRun<3>::print_step(const StepStatistics &);
  template void SceneRun<3>::report_end();
  template void SceneRun<3>::print_final_probes();
} // namespace vbe
