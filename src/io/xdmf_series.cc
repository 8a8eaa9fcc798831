#include <vbe/io/output_error.h>
#include <vbe/io/xdmf_series.h>

#include <deal.II/base/data_out_base.h>
#include <deal.II/base/mpi.h>

#include <hdf5.h>

#include <algorithm>
#include <cstdio>
#include <iomanip>
#include <ostream>

namespace vbe
{
  namespace
  {
    // HDF5 prints its error stack to stderr on every failed call; the run
    // reports a failure in one line of its own instead.
    class SilentHdf5Errors
    {
    public:
      SilentHdf5Errors()
      {
        H5Eget_auto2(H5E_DEFAULT, &function, &data);
        H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
      }
      ~SilentHdf5Errors()
      {
        H5Eset_auto2(H5E_DEFAULT, function, data);
      }

    private:
      H5E_auto2_t function = nullptr;
      void       *data     = nullptr;
    };

    std::string
    topology(const XdmfFrame &frame)
    {
      if (frame.dim == 2)
        return frame.vertices_per_cell == 3 ? "Triangle" : "Quadrilateral";
      return frame.vertices_per_cell == 4 ? "Tetrahedron" : "Hexahedron";
    }

    // One frame of the temporal collection: its time at full precision
    // (deal.II's XDMFEntry prints 6 digits), mesh and fields by reference
    // into its HDF5 file.
    void
    write_grid(std::ostream &out, const XdmfFrame &frame)
    {
      const auto data_item = [&](const std::uint64_t rows,
                                 const unsigned int  columns,
                                 const std::string  &type,
                                 const std::string  &set) {
        out << "          <DataItem Dimensions=\"" << rows << ' ' << columns
            << "\" NumberType=\"" << type << "\" Precision=\""
            << (type == "Float" ? 8 : 4) << "\" Format=\"HDF\">\n"
            << "            " << frame.file << ":/" << set << '\n'
            << "          </DataItem>\n";
      };
      out << std::setprecision(15) << "      <Grid Name=\"mesh\" "
          << "GridType=\"Uniform\">\n"
          << "        <Time Value=\"" << frame.time << "\"/>\n"
          << "        <Geometry GeometryType=\""
          << (frame.dim == 2 ? "XY" : "XYZ") << "\">\n";
      data_item(frame.n_nodes, frame.dim, "Float", "nodes");
      out << "        </Geometry>\n"
          << "        <Topology TopologyType=\"" << topology(frame)
          << "\" NumberOfElements=\"" << frame.n_cells << "\">\n";
      data_item(frame.n_cells, frame.vertices_per_cell, "UInt", "cells");
      out << "        </Topology>\n";
      for (const auto &[name, components] : frame.fields)
        {
          out << "        <Attribute Name=\"" << name << "\" AttributeType=\""
              << (components > 1 ? "Vector" : "Scalar")
              << "\" Center=\"Node\">\n";
          data_item(frame.n_nodes, components, "Float", name);
          out << "        </Attribute>\n";
        }
      out << "      </Grid>\n";
    }

    // Rows and columns of a two-dimensional data set of an open file.
    std::pair<hsize_t, hsize_t>
    extent(const hid_t file, const std::string &name)
    {
      hsize_t     dims[2] = {0, 0};
      const hid_t set     = H5Dopen2(file, name.c_str(), H5P_DEFAULT);
      if (set < 0)
        return {0, 0};
      const hid_t space = H5Dget_space(set);
      const int   rank  = space < 0 ? -1 : H5Sget_simple_extent_ndims(space);
      if (rank == 2)
        H5Sget_simple_extent_dims(space, dims, nullptr);
      if (space >= 0)
        H5Sclose(space);
      H5Dclose(set);
      return {dims[0], dims[1]};
    }

    herr_t
    collect_name(hid_t, const char *name, const H5L_info_t *, void *names)
    {
      static_cast<std::vector<std::string> *>(names)->emplace_back(name);
      return 0;
    }
  } // namespace

  template <int dim>
  XdmfFrame
  write_hdf5_frame(const dealii::DataOut<dim> &data_out,
                   const std::string          &directory,
                   const std::string          &file,
                   const double                time,
                   const MPI_Comm              comm,
                   std::string                &failure)
  {
    namespace MPI       = dealii::Utilities::MPI;
    const auto &patches = data_out.get_patches();
    // deal.II's writer takes the cell shape from this rank's first patch.
    if (MPI::min(patches.empty() ? 0u : 1u, comm) == 0)
      {
        failure = "Output/Format = xdmf needs cells on every rank, and one "
                  "rank owns none (use fewer ranks or vtu)";
        return {};
      }
    // No merging of shared vertices: cell fields (J, von Mises, ...) are
    // discontinuous, and the points stay those of the VTU.
    dealii::DataOutBase::DataOutFilter filter(
      dealii::DataOutBase::DataOutFilterFlags(false, true));
    data_out.write_filtered_data(filter);

    XdmfFrame frame;
    frame.time              = time;
    frame.file              = file;
    frame.dim               = dim;
    frame.n_nodes           = MPI::sum<std::uint64_t>(filter.n_nodes(), comm);
    frame.n_cells           = MPI::sum<std::uint64_t>(filter.n_cells(), comm);
    frame.vertices_per_cell = patches[0].reference_cell.n_vertices();
    for (unsigned int i = 0; i < filter.n_data_sets(); ++i)
      frame.fields.emplace_back(filter.get_data_set_name(i),
                                filter.get_data_set_dim(i));
    std::sort(frame.fields.begin(), frame.fields.end());

    const std::string path      = directory + "/" + file;
    const std::string temporary = path + ".tmp";
    try
      {
        const SilentHdf5Errors silent;
        data_out.write_hdf5_parallel(filter, temporary, comm);
      }
    catch (const std::exception &)
      {
        failure = "cannot write " + path +
                  " (disk full or directory not writable)";
      }
    failure = failure_on_any_rank(failure, comm,
                                  "another rank could not write " + path);
    const bool root = MPI::this_mpi_process(comm) == 0;
    if (!failure.empty())
      {
        if (root)
          std::remove(temporary.c_str());
        return {};
      }
    if (root && std::rename(temporary.c_str(), path.c_str()) != 0)
      {
        std::remove(temporary.c_str());
        failure = "cannot rename " + temporary + " to " + path;
      }
    return frame;
  }

  XdmfFrame
  read_hdf5_frame(const std::string &directory,
                  const std::string &file,
                  const double       time)
  {
    const std::string      path = directory + "/" + file;
    const SilentHdf5Errors silent;
    const hid_t h5 = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    if (h5 < 0)
      throw OutputError("cannot read " + path +
                        " (a frame of the series to continue)");
    std::vector<std::string> names;
    H5Literate(h5, H5_INDEX_NAME, H5_ITER_INC, nullptr, collect_name, &names);
    XdmfFrame frame;
    frame.time = time;
    frame.file = file;
    for (const std::string &name : names)
      {
        const auto [rows, columns] = extent(h5, name);
        if (name == "nodes")
          {
            frame.n_nodes = rows;
            frame.dim     = columns;
          }
        else if (name == "cells")
          {
            frame.n_cells           = rows;
            frame.vertices_per_cell = columns;
          }
        else
          frame.fields.emplace_back(name, columns);
      }
    H5Fclose(h5);
    std::sort(frame.fields.begin(), frame.fields.end());
    if (frame.n_nodes == 0 || frame.n_cells == 0)
      throw OutputError(path + " has no mesh (not a frame of vbe's)");
    return frame;
  }

  void
  write_xdmf_index(const std::string &path, const std::vector<XdmfFrame> &frames)
  {
    write_whole_file(path, [&](std::ostream &out) {
      out << "<?xml version=\"1.0\" ?>\n"
          << "<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
          << "<Xdmf Version=\"2.0\">\n"
          << "  <Domain>\n"
          << "    <Grid Name=\"CellTime\" GridType=\"Collection\" "
             "CollectionType=\"Temporal\">\n";
      for (const XdmfFrame &frame : frames)
        write_grid(out, frame);
      out << "    </Grid>\n"
          << "  </Domain>\n"
          << "</Xdmf>\n";
    });
  }

  template XdmfFrame
  write_hdf5_frame<2>(const dealii::DataOut<2> &, const std::string &,
                      const std::string &, double, MPI_Comm, std::string &);
  template XdmfFrame
  write_hdf5_frame<3>(const dealii::DataOut<3> &, const std::string &,
                      const std::string &, double, MPI_Comm, std::string &);
} // namespace vbe
