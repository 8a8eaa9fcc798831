#include <vbe/io/probes.h>
#include <vbe/base/input_error.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/grid/grid_tools.h>

#include <limits>
#include <sstream>

namespace vbe
{
  template <int dim>
  Probes<dim>::Probes(const Discretization<dim>                &discretization,
                      const std::vector<std::vector<double>> &coordinates,
                      const std::string                        &scene_file)
    : disc(discretization)
  {
    const MPI_Comm     comm    = disc.communicator();
    const unsigned int my_rank = dealii::Utilities::MPI::this_mpi_process(comm);
    for (const auto &c : coordinates)
      {
        dealii::Point<dim> p;
        for (unsigned int d = 0; d < dim; ++d)
          p[d] = c[d];
        points.push_back(p);

        typename dealii::DoFHandler<dim>::active_cell_iterator cell;
        dealii::Point<dim>                                      reference;
        bool                                                    found = false;
        try
          {
            const auto pair = dealii::GridTools::find_active_cell_around_point(
              disc.mapping, disc.dof_handler, p);
            cell      = pair.first;
            reference = pair.second;
            found     = cell.state() == dealii::IteratorState::valid &&
                    cell->is_locally_owned();
          }
        catch (...)
          {
            found = false; // not in this rank's part of the mesh
          }
        // The lowest rank that owns a cell around the point evaluates it.
        const unsigned int owner = dealii::Utilities::MPI::min(
          found ? my_rank : std::numeric_limits<unsigned int>::max(), comm);
        if (owner == std::numeric_limits<unsigned int>::max())
          {
            std::ostringstream where;
            where << "point (" << p << ") is outside the mesh";
            throw InputError(scene_file, "Output/Probe points", where.str());
          }
        owned.push_back(owner == my_rank);
        cells.push_back(cell);
        reference_points.push_back(reference);
      }
  }

  template <int dim>
  std::vector<dealii::Tensor<1, dim>>
  Probes<dim>::evaluate(const VectorType &u) const
  {
    VectorType ghosted;
    disc.reinit_ghosted_vector(ghosted);
    ghosted = u;
    std::vector<double> values(points.size() * dim, 0.0);
    for (std::size_t k = 0; k < points.size(); ++k)
      if (owned[k])
        {
          const dealii::Quadrature<dim> at_point(reference_points[k]);
          dealii::FEValues<dim> fe_values(disc.mapping, disc.fe, at_point,
                                          dealii::update_values);
          fe_values.reinit(cells[k]);
          std::vector<dealii::Vector<double>> value(1,
                                                    dealii::Vector<double>(dim));
          fe_values.get_function_values(ghosted, value);
          for (unsigned int d = 0; d < dim; ++d)
            values[k * dim + d] = value[0](d);
        }
    dealii::Utilities::MPI::sum(values, disc.communicator(), values);
    std::vector<dealii::Tensor<1, dim>> result(points.size());
    for (std::size_t k = 0; k < points.size(); ++k)
      for (unsigned int d = 0; d < dim; ++d)
        result[k][d] = values[k * dim + d];
    return result;
  }

  template class Probes<2>;
  template class Probes<3>;
} // namespace vbe
