#include <vbe/io/output_error.h>
#include <vbe/io/solution_writer.h>

#include <deal.II/base/data_out_base.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/numerics/data_out.h>

#include <deal.II/numerics/data_postprocessor.h>

#include <cmath>
#include <deque>
#include <fstream>
#include <memory>

namespace vbe
{
  namespace
  {
    // von Mises stress of the Cauchy stress sigma = P F^T / J (plane strain
    // in 2D ignores sigma_33, which the 2D models do not provide).
    template <int dim>
    double
    von_mises(const dealii::Tensor<2, dim> &P, const dealii::Tensor<2, dim> &F)
    {
      const double                 J     = dealii::determinant(F);
      const dealii::Tensor<2, dim> sigma = P * dealii::transpose(F) / J;
      const dealii::Tensor<2, dim> dev =
        sigma - dealii::trace(sigma) / dim *
                  dealii::Tensor<2, dim>(dealii::unit_symmetric_tensor<dim>());
      return std::sqrt(1.5 * dealii::scalar_product(dev, dev));
    }

    // A nodal scalar kept in every component of a vector of the
    // displacement's layout: its first component.
    template <int dim>
    class FirstComponent : public dealii::DataPostprocessorScalar<dim>
    {
    public:
      explicit FirstComponent(const std::string &name)
        : dealii::DataPostprocessorScalar<dim>(name, dealii::update_values)
      {}

      void
      evaluate_vector_field(
        const dealii::DataPostprocessorInputs::Vector<dim> &inputs,
        std::vector<dealii::Vector<double>> &computed) const override
      {
        for (unsigned int q = 0; q < computed.size(); ++q)
          computed[q](0) = inputs.solution_values[q](0);
      }
    };

    // A frame's fields from its callers, ghosted, with the extractors of
    // their scalars (DataOut keeps references to both).
    template <int dim>
    struct KeptFields
    {
      std::deque<VectorType>                            vectors;
      std::vector<std::unique_ptr<FirstComponent<dim>>> scalars;
    };

    template <int dim>
    void
    add_fields(const Discretization<dim> &disc,
               const std::vector<typename SolutionWriter<dim>::ExtraField> &extra,
               dealii::DataOut<dim> &data_out,
               KeptFields<dim>      &kept)
    {
      for (const auto &field : extra)
        {
          disc.reinit_ghosted_vector(kept.vectors.emplace_back());
          kept.vectors.back() = field.values;
          if (field.scalar)
            {
              kept.scalars.push_back(
                std::make_unique<FirstComponent<dim>>(field.name));
              data_out.add_data_vector(kept.vectors.back(),
                                       *kept.scalars.back());
            }
          else
            data_out.add_data_vector(
              kept.vectors.back(), std::vector<std::string>(dim, field.name),
              dealii::DataOut<dim>::type_dof_data,
              std::vector<
                dealii::DataComponentInterpretation::DataComponentInterpretation>(
                dim, dealii::DataComponentInterpretation::component_is_part_of_vector));
        }
    }
  } // namespace

  template <int dim>
  SolutionWriter<dim>::SolutionWriter(const std::string         &directory_,
                                      const Discretization<dim> &discretization,
                                      const ElasticTerm<dim>    &elastic_,
                                      const std::string         &format)
    : directory(directory_)
    , disc(discretization)
    , elastic(elastic_)
    , xdmf(format == "xdmf")
  {}

  template <int dim>
  typename SolutionWriter<dim>::CellFields
  SolutionWriter<dim>::cell_fields(const VectorType &u_ghosted) const
  {
    const auto &tria = disc.triangulation;
    CellFields  fields;
    fields.jacobian.reinit(tria.n_active_cells());
    fields.von_mises.reinit(tria.n_active_cells());
    fields.material_id.reinit(tria.n_active_cells());
    fields.mpi_rank.reinit(tria.n_active_cells());

    dealii::FEValues<dim> fe_values(disc.mapping, disc.fe, disc.quadrature,
                                    dealii::update_gradients |
                                      dealii::update_JxW_values);
    const dealii::FEValuesExtractors::Vector displacement(0);
    std::vector<dealii::Tensor<2, dim>>      grad_u(disc.quadrature.size());
    for (const auto &cell : disc.dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          fe_values.reinit(cell);
          fe_values[displacement].get_function_gradients(u_ghosted, grad_u);
          const auto &model  = elastic.material(cell->material_id());
          double      volume = 0, J_sum = 0, vm_sum = 0;
          for (const unsigned int q : fe_values.quadrature_point_indices())
            {
              const dealii::Tensor<2, dim> F =
                dealii::unit_symmetric_tensor<dim>() + grad_u[q];
              const double J = dealii::determinant(F);
              volume += fe_values.JxW(q);
              J_sum += J * fe_values.JxW(q);
              if (J > 0 || model.defined_for_inverted())
                vm_sum +=
                  von_mises(model.first_piola_stress(F), F) * fe_values.JxW(q);
            }
          const auto index          = cell->active_cell_index();
          fields.jacobian(index)    = J_sum / volume;
          fields.von_mises(index)   = vm_sum / volume;
          fields.material_id(index) = cell->material_id();
          fields.mpi_rank(index)    = tria.locally_owned_subdomain();
        }
    return fields;
  }

  template <int dim>
  void
  SolutionWriter<dim>::write(const unsigned int step,
                             const double       time,
                             const VectorType  &u,
                             const VectorType  &v)
  {
    VectorType u_ghosted, v_ghosted;
    disc.reinit_ghosted_vector(u_ghosted);
    disc.reinit_ghosted_vector(v_ghosted);
    u_ghosted = u;
    v_ghosted = v;
    const CellFields fields = cell_fields(u_ghosted);
    KeptFields<dim>  kept; // the callers' fields: must outlive data_out

    // The field list: what ParaView shows.
    dealii::DataOut<dim> data_out;
    data_out.attach_dof_handler(disc.dof_handler);
    const std::vector<dealii::DataComponentInterpretation::DataComponentInterpretation>
      vector_field(dim,
                   dealii::DataComponentInterpretation::component_is_part_of_vector);
    data_out.add_data_vector(u_ghosted,
                             std::vector<std::string>(dim, "displacement"),
                             dealii::DataOut<dim>::type_dof_data,
                             vector_field);
    data_out.add_data_vector(v_ghosted,
                             std::vector<std::string>(dim, "velocity"),
                             dealii::DataOut<dim>::type_dof_data,
                             vector_field);
    data_out.add_data_vector(fields.jacobian, "J");
    data_out.add_data_vector(fields.von_mises, "von_mises");
    data_out.add_data_vector(fields.material_id, "material_id");
    data_out.add_data_vector(fields.mpi_rank, "mpi_rank");
    for (const auto &source : field_sources)
      add_fields(disc, source(u), data_out, kept);
    // Curved cells are written as Lagrange cells of the mapping's degree,
    // their inner points mapped too, so that ParaView draws them curved.
    const bool curved = disc.mapping_degree() > 1 && !disc.is_simplex();
    data_out.build_patches(disc.mapping,
                           disc.fe.degree,
                           curved ? dealii::DataOut<dim>::curved_inner_cells :
                                    dealii::DataOut<dim>::curved_boundary);

    dealii::DataOutBase::VtkFlags flags;
    flags.time  = time;
    flags.cycle = step;
    flags.write_higher_order_cells = curved;
    // zlib's best compression cost 1 s per file at 70k dofs; best_speed
    // writes the same data at a fraction of the time (doc/performance.md).
    flags.compression_level = dealii::DataOutBase::VtkFlags::best_speed;
    data_out.set_flags(flags);

    // Every rank's verdict is shared, so that all stop together; the
    // series names a frame only once every piece of it is whole.
    const MPI_Comm comm = disc.communicator();
    std::string    failure;
    const auto     stop_if_any_failed = [&]() {
      const std::string why = failure_on_any_rank(
        failure, comm, "another rank could not write its output");
      if (!why.empty())
        throw OutputError(why);
    };
    const std::string master = xdmf ?
                                 write_hdf5(data_out, step, time, failure) :
                                 write_pieces(data_out, step, failure);
    stop_if_any_failed();
    records.emplace_back(time, master);
    write_series_record(failure);
    stop_if_any_failed();
  }

  template <int dim>
  std::string
  SolutionWriter<dim>::write_pieces(const dealii::DataOut<dim> &data_out,
                                    const unsigned int          step,
                                    std::string                &failure) const
  {
    const MPI_Comm     comm    = disc.communicator();
    const unsigned int n_ranks = dealii::Utilities::MPI::n_mpi_processes(comm);
    const unsigned int my_rank = dealii::Utilities::MPI::this_mpi_process(comm);
    const std::string  base =
      "solution-" + dealii::Utilities::int_to_string(step, 5);
    const auto piece = [&](const unsigned int r) {
      return n_ranks == 1 ? base + ".vtu" :
                            base + "." + dealii::Utilities::int_to_string(r, 4) +
                              ".vtu";
    };
    try
      {
        write_whole_file(directory + "/" + piece(my_rank),
                         [&](std::ostream &out) { data_out.write_vtu(out); });
      }
    catch (const OutputError &e)
      {
        failure = e.what();
      }
    if (n_ranks == 1)
      return piece(0);
    const std::string master = base + ".pvtu";
    if (my_rank == 0)
      {
        std::vector<std::string> pieces;
        for (unsigned int r = 0; r < n_ranks; ++r)
          pieces.push_back(piece(r));
        try
          {
            write_whole_file(directory + "/" + master, [&](std::ostream &out) {
              data_out.write_pvtu_record(out, pieces);
            });
          }
        catch (const OutputError &e)
          {
            failure = e.what();
          }
      }
    return master;
  }

  template <int dim>
  std::string
  SolutionWriter<dim>::write_hdf5(const dealii::DataOut<dim> &data_out,
                                  const unsigned int          step,
                                  const double                time,
                                  std::string                &failure)
  {
    const std::string file =
      "solution-" + dealii::Utilities::int_to_string(step, 5) + ".h5";
    const XdmfFrame frame = write_hdf5_frame(data_out, directory, file, time,
                                             disc.communicator(), failure);
    if (failure.empty())
      xdmf_frames.push_back(frame);
    return file;
  }

  template <int dim>
  void
  SolutionWriter<dim>::write_series_record(std::string &failure) const
  {
    if (dealii::Utilities::MPI::this_mpi_process(disc.communicator()) == 0)
      try
        {
          if (xdmf)
            write_xdmf_index(directory + "/solution.xdmf", xdmf_frames);
          else
            write_whole_file(directory + "/solution.pvd",
                             [&](std::ostream &out) {
                               dealii::DataOutBase::write_pvd_record(out,
                                                                     records);
                             });
        }
      catch (const OutputError &e)
        {
          failure = e.what();
        }
  }

  template <int dim>
  void
  SolutionWriter<dim>::restore_series(
    std::vector<std::pair<double, std::string>> frames)
  {
    records = std::move(frames);
    std::string failure;
    // The layout of each frame is in its file (rank 0 writes the index).
    xdmf_frames.clear();
    if (xdmf &&
        dealii::Utilities::MPI::this_mpi_process(disc.communicator()) == 0)
      try
        {
          for (const auto &[time, file] : records)
            xdmf_frames.push_back(read_hdf5_frame(directory, file, time));
        }
      catch (const OutputError &e)
        {
          failure = e.what();
        }
    if (failure.empty())
      write_series_record(failure);
    failure = failure_on_any_rank(failure, disc.communicator(),
                                  "rank 0 could not write the series index");
    if (!failure.empty())
      throw OutputError(failure);
  }

  template class SolutionWriter<2>;
  template class SolutionWriter<3>;
} // namespace vbe
