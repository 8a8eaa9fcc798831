#pragma once

#include <vbe/energy/elastic_term.h>
#include <vbe/fem/discretization.h>
#include <vbe/io/xdmf_series.h>

#include <deal.II/lac/vector.h>
#include <deal.II/numerics/data_out.h>

#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace vbe
{
  /**
   * @brief Writes solution-NNNNN.vtu (with a .pvtu record under MPI) and
   * keeps solution.pvd up to date, so that ParaView can open a run while
   * it is still going; or, in the format "xdmf", solution-NNNNN.h5 (all
   * ranks into one file) and solution.xdmf, with the same fields.
   * Fields: displacement, velocity (nodal), J and von Mises stress (cell
   * averages over the quadrature points), material id and MPI rank.
   * Apply "Warp By Vector" on displacement to see the deformed body.
   */
  template <int dim>
  class SolutionWriter
  {
  public:
    /** @p format: "vtu" or "xdmf" (Output/Format). */
    SolutionWriter(const std::string         &directory,
                   const Discretization<dim> &discretization,
                   const ElasticTerm<dim>    &elastic,
                   const std::string         &format = "vtu");

    /** A field the caller adds to a frame (the contact forces): an owned
     * vector of the displacement's layout, written per node as a vector
     * of dim components or, if @p scalar, as its first component. */
    struct ExtraField
    {
      std::string name;
      VectorType  values;
      bool        scalar = false;
    };

    /** The fields of a frame at u (collective), as the caller computes
     * them: a scene's contact forces. */
    using FieldSource =
      std::function<std::vector<ExtraField>(const VectorType &u)>;

    /** From now on every frame also has the fields of @p source. */
    void
    add_field_source(FieldSource source)
    {
      field_sources.push_back(std::move(source));
    }

    void
    write(unsigned int step, double time, const VectorType &u,
          const VectorType &v);

    /** The series so far: (time, file name) per frame. */
    const std::vector<std::pair<double, std::string>> &
    series() const
    {
      return records;
    }

    /** Continues the series of a checkpoint and writes its solution.pvd
     * or solution.xdmf (collective; OutputError if it cannot be written,
     * or, for xdmf, a frame of the series cannot be read). */
    void
    restore_series(std::vector<std::pair<double, std::string>> frames);

  private:
    /** Per-cell fields: J and von Mises averaged over the cell, the
     * material id and the rank that owns the cell. */
    struct CellFields
    {
      dealii::Vector<float> jacobian, von_mises, material_id, mpi_rank;
    };

    CellFields
    cell_fields(const VectorType &u_ghosted) const;

    /** This rank's piece and, under MPI, rank 0's .pvtu record; returns
     * the file the series names for this step. */
    std::string
    write_pieces(const dealii::DataOut<dim> &data_out,
                 unsigned int                step,
                 std::string                &failure) const;

    /** solution-NNNNN.h5 of all ranks; returns its name and appends its
     * layout to xdmf_frames (unless @p failure is set, on every rank). */
    std::string
    write_hdf5(const dealii::DataOut<dim> &data_out,
               unsigned int                step,
               double                      time,
               std::string                &failure);

    /** solution.pvd (or solution.xdmf) from records (rank 0); a failure
     * goes to @p failure. */
    void
    write_series_record(std::string &failure) const;

    std::string                              directory;
    const Discretization<dim>               &disc;
    const ElasticTerm<dim>                  &elastic;
    std::vector<std::pair<double, std::string>> records;
    std::vector<FieldSource>                    field_sources;
    const bool                               xdmf; // else vtu
    std::vector<XdmfFrame>                   xdmf_frames; // one per record
  };
} // namespace vbe
