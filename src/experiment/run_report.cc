#include <vbe/experiment/scene_run.h>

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
        << linear.solver
        << (linear.solver == "cg" || linear.solver == "gmres" ?
              "+" + linear.preconditioner :
              std::string())
        << (scene.linear.solver == "auto" ? " (auto)" : "") << "\n"
        << " step       time         dt  its  lin        |grad|"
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
    out << "vbe: output in " << dir
        << "/ (open solution.pvd in ParaView)\n";
  }

  template void SceneRun<2>::print_header();
  template void SceneRun<2>::print_step(const StepStatistics &);
  template void SceneRun<2>::report_end();
  template void SceneRun<3>::print_header();
  template void SceneRun<3>::print_step(const StepStatistics &);
  template void SceneRun<3>::report_end();
} // namespace vbe
