#pragma once

#include <deal.II/numerics/data_out.h>

#include <mpi.h>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace vbe
{
  /**
   * @brief What solution.xdmf says about one frame: its HDF5 file (mesh
   * and fields in one), time, sizes and fields (name, components; vectors
   * have 3, as XDMF wants, also in 2D).
   */
  struct XdmfFrame
  {
    double                                           time = 0.0;
    std::string                                      file;
    unsigned int                                     dim               = 0;
    std::uint64_t                                    n_nodes           = 0;
    std::uint64_t                                    n_cells           = 0;
    unsigned int                                     vertices_per_cell = 0;
    std::vector<std::pair<std::string, unsigned int>> fields;
  };

  /**
   * Writes the patches of @p data_out into directory/file, all ranks
   * together (collective HDF5), first under "<file>.tmp", renamed once
   * every rank has written its part. Every point of every patch is kept
   * (no merging of vertices), so the points and values are those of the
   * VTU. Returns the frame's layout (the same on every rank); a failure
   * of any rank goes to @p failure on every rank, and nothing named
   * @p file is left behind then.
   */
  template <int dim>
  XdmfFrame
  write_hdf5_frame(const dealii::DataOut<dim> &data_out,
                   const std::string          &directory,
                   const std::string          &file,
                   double                      time,
                   MPI_Comm                    comm,
                   std::string                &failure);

  /** The layout of a frame written before (to resume its series), read
   * from directory/file by this rank alone; OutputError if it cannot. */
  XdmfFrame
  read_hdf5_frame(const std::string &directory,
                  const std::string &file,
                  double             time);

  /** The series index (XDMF 2, a temporal collection of the frames) at
   * @p path, written whole or not at all (OutputError). */
  void
  write_xdmf_index(const std::string &path, const std::vector<XdmfFrame> &frames);
} // namespace vbe
