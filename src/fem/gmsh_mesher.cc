// A geometry (.geo, .step, ...) meshed at run time by the gmsh API. gmsh
// runs in a forked child: its messages never reach the terminal, its
// global state lives and dies with the child, and a crash inside gmsh
// (gmsh 4.8 segfaults on some geometries and algorithms) is reported as
// a bad input instead of ending vbe. The child writes the .msh that
// `gmsh -2|-3 -format msh22` would write; the caller reads it through
// the same GridIn path as a .msh file (mesh_factory.cc).

#include <vbe/base/input_error.h>
#include <vbe/fem/gmsh_mesher.h>

#include <deal.II/base/mpi.h>
#include <deal.II/grid/grid_in.h>

#include <gmsh.h>

#include <sys/types.h>
#include <sys/wait.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>
#include <unistd.h>
#include <utility>
#include <vector>

namespace vbe
{
  namespace
  {
    // gmsh's numbers of the algorithm names of Mesh algorithm and Mesh
    // volume algorithm; "default" is not set at all.
    int
    algorithm_number(const std::string &name, const bool volume)
    {
      static const std::map<std::string, int> surface = {
        {"meshadapt", 1},
        {"automatic", 2},
        {"delaunay", 5},
        {"frontal_delaunay", 6},
        {"bamg", 7},
        {"frontal_delaunay_quads", 8},
        {"packing_parallelograms", 9}};
      static const std::map<std::string, int> solid = {{"delaunay", 1},
                                                       {"frontal", 4},
                                                       {"mmg3d", 7}};
      const auto &names = volume ? solid : surface;
      const auto  found = names.find(name);
      return found == names.end() ? 0 : found->second;
    }

    // The options of the scene, after the file is read: an entry that is
    // set wins over an option the .geo sets; the defaults set nothing.
    void
    set_meshing_options(const unsigned int                 dimension,
                        const MeshParameters::GmshMeshing &meshing)
    {
      if (meshing.mesh_size > 0)
        gmsh::option::setNumber("Mesh.MeshSizeMax", meshing.mesh_size);
      if (const int a = algorithm_number(meshing.algorithm, false))
        gmsh::option::setNumber("Mesh.Algorithm", a);
      if (const int a = algorithm_number(meshing.volume_algorithm, true))
        gmsh::option::setNumber("Mesh.Algorithm3D", a);
      if (meshing.recombine == "recombine")
        {
          gmsh::option::setNumber("Mesh.RecombineAll", 1);
          if (dimension == 3)
            gmsh::option::setNumber("Mesh.Recombine3DAll", 1);
        }
      else if (meshing.recombine == "subdivide")
        gmsh::option::setNumber("Mesh.SubdivisionAlgorithm",
                                dimension == 2 ? 1 : 2);
      gmsh::option::setNumber("Mesh.ElementOrder", meshing.element_order);
    }

    // gmsh's last error, or @p otherwise if it has none.
    std::string
    last_error(const std::string &otherwise)
    {
      std::string error;
      try
        {
          gmsh::logger::getLastError(error);
        }
      catch (...) // gmsh not initialized (or finalized): no message
        {
        }
      return error.empty() ? otherwise : error;
    }

    // gmsh saves only the elements of physical groups when there are any:
    // groups without one of the mesh's dimension would lose every cell.
    void
    check_cells_kept(const unsigned int dimension)
    {
      std::vector<int> types;
      gmsh::model::mesh::getElementTypes(types, dimension);
      if (types.empty())
        {
          const std::string error = last_error("");
          throw GmshFailure("gmsh made no " + std::to_string(dimension) +
                            "D elements: the geometry has no " +
                            (dimension == 2 ? "surfaces" : "volumes") +
                            " to mesh" +
                            (error.empty() ? "" : " (" + error + ")"));
        }
      gmsh::vectorpair all, cells;
      gmsh::model::getPhysicalGroups(all);
      gmsh::model::getPhysicalGroups(cells, dimension);
      if (!all.empty() && cells.empty())
        throw GmshFailure(
          "the geometry has physical groups but none of dimension " +
          std::to_string(dimension) +
          ": gmsh would save no cell (add e.g. 'Physical " +
          (dimension == 2 ? "Surface" : "Volume") + "(1) = {...};')");
    }

    // A Mesh size far below the geometry's size (a typo: 1e-5 for 1e-2)
    // would mesh for hours or exhaust memory before the memory estimate
    // sees the mesh: refused from the bounding box, as the generators'
    // 1e7 coarse cells are. About 6 tetrahedra per h^3, 2 triangles per h^2.
    void
    check_mesh_size(const unsigned int dimension, const double size)
    {
      if (size <= 0)
        return;
      double lower[3], upper[3];
      gmsh::model::getBoundingBox(
        -1, -1, lower[0], lower[1], lower[2], upper[0], upper[1], upper[2]);
      double cells = dimension == 2 ? 2 : 6;
      for (unsigned int d = 0; d < dimension; ++d)
        cells *= std::max(1.0, (upper[d] - lower[d]) / size);
      if (cells > 1e7)
        {
          std::ostringstream why;
          why << "Mesh size " << size << " would make about " << std::setprecision(2)
              << cells << " cells in the geometry's bounding box, more "
              << "than 1e7; make fine meshes with Mesh/Global refinements, "
              << "which the memory estimate checks";
          throw GmshFailure(why.str());
        }
    }

    // The whole of gmsh's work, in the child: throws what gmsh throws.
    void
    run_gmsh(const std::string                 &file,
             const unsigned int                 dimension,
             const MeshParameters::GmshMeshing &meshing,
             const std::string                 &output)
    {
      // Geometry numbers go in as on gmsh's command line (-setnumber),
      // before the file is read.
      std::vector<std::string> arguments = {"vbe"};
      for (const auto &[name, value] : meshing.numbers)
        {
          char text[32];
          std::snprintf(text, sizeof(text), "%.17g", value);
          arguments.insert(arguments.end(), {"-setnumber", name, text});
        }
      std::vector<char *> argv;
      for (auto &a : arguments)
        argv.push_back(a.data());
      // No configuration files: the mesh must not depend on ~/.gmshrc.
      gmsh::initialize(static_cast<int>(argv.size()), argv.data(), false);
      gmsh::option::setNumber("General.Terminal", 0);
      gmsh::open(file);
      const int geometry_dimension = gmsh::model::getDimension();
      if (geometry_dimension > static_cast<int>(dimension))
        throw GmshFailure("the geometry is " +
                          std::to_string(geometry_dimension) +
                          "D, the scene " + std::to_string(dimension) +
                          "D (Dimension)");
      check_mesh_size(dimension, meshing.mesh_size);
      set_meshing_options(dimension, meshing);
      gmsh::model::mesh::generate(static_cast<int>(dimension));
      check_cells_kept(dimension);
      // An error gmsh logged without throwing (a surface it could not
      // mesh) fails the mesh too.
      const std::string error = last_error("");
      if (!error.empty())
        throw GmshFailure(error);
      gmsh::option::setNumber("Mesh.MshFileVersion", 2.2);
      gmsh::write(output);
      gmsh::finalize();
    }

    // The child: meshes, writes its reason (empty: none) to @p report,
    // and leaves without running the parent's exit handlers (MPI).
    [[noreturn]] void
    child(const std::string                 &file,
          const unsigned int                 dimension,
          const MeshParameters::GmshMeshing &meshing,
          const std::string                 &output,
          const int                          report)
    {
      // Nothing of gmsh's reaches the terminal; VBE_GMSH_DEBUG=1 keeps its
      // stderr, to see what gmsh says when it crashes.
      const int nowhere = ::open("/dev/null", O_RDWR);
      if (nowhere >= 0)
        for (const int fd : {0, 1, std::getenv("VBE_GMSH_DEBUG") ? 0 : 2})
          ::dup2(nowhere, fd);
      std::string why;
      try
        {
          run_gmsh(file, dimension, meshing, output);
        }
      catch (const std::string &error) // gmsh's API throws its message
        {
          why = error;
        }
      catch (const std::exception &e)
        {
          why = e.what();
        }
      catch (...)
        {
          why = last_error("gmsh failed without a message");
        }
      for (std::size_t done = 0; done < why.size();)
        {
          const ssize_t n = ::write(report, why.data() + done, why.size() - done);
          if (n <= 0)
            break;
          done += static_cast<std::size_t>(n);
        }
      ::_exit(why.empty() ? 0 : 1);
    }

    // Everything the child wrote to @p report, until it closes it.
    std::string
    read_all(const int report)
    {
      std::string text;
      char        buffer[4096];
      for (;;)
        {
          const ssize_t n = ::read(report, buffer, sizeof(buffer));
          if (n > 0)
            text.append(buffer, static_cast<std::size_t>(n));
          else if (n == 0 || errno != EINTR)
            return text;
        }
    }

    // A file name of our own for the child's .msh.
    std::string
    temporary_mesh_file()
    {
      std::string name =
        (std::filesystem::temp_directory_path() / "vbe_gmsh_XXXXXX.msh")
          .string();
      const int fd = ::mkstemps(name.data(), 4);
      if (fd < 0)
        throw GmshFailure("cannot make a temporary file in " +
                          std::filesystem::temp_directory_path().string() +
                          ": " + std::strerror(errno));
      ::close(fd);
      return name;
    }

    // How the child ended, as a reason; empty if it meshed.
    std::string
    child_verdict(const int status, const std::string &reason)
    {
      if (WIFSIGNALED(status))
        return "gmsh crashed (signal " + std::to_string(WTERMSIG(status)) +
               ", " + strsignal(WTERMSIG(status)) +
               ") while meshing; try another Mesh algorithm or Mesh size";
      if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
        return reason.empty() ? "gmsh failed without a message" : reason;
      return "";
    }
  } // namespace

  std::string
  mesh_geometry(const std::string                 &file,
                const unsigned int                 dimension,
                const MeshParameters::GmshMeshing &meshing)
  {
    const std::string output = temporary_mesh_file();
    int               report[2];
    if (::pipe(report) != 0)
      {
        const std::string why = std::strerror(errno);
        std::error_code   ignored;
        std::filesystem::remove(output, ignored);
        throw GmshFailure("cannot make a pipe: " + why);
      }
    std::fflush(nullptr); // the child must not write our buffers again
    const pid_t pid = ::fork();
    if (pid == 0)
      {
        ::close(report[0]);
        child(file, dimension, meshing, output, report[1]);
      }
    ::close(report[1]);
    if (pid < 0)
      {
        ::close(report[0]);
        std::filesystem::remove(output);
        throw GmshFailure(std::string("cannot start gmsh: fork failed: ") +
                          std::strerror(errno));
      }
    const std::string reason = read_all(report[0]);
    ::close(report[0]);
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR)
      {
      }
    std::string why = child_verdict(status, reason);
    for (char &c : why) // gmsh's messages may span lines; ours is one
      c = c == '\n' || c == '\r' ? ' ' : c;
    std::ostringstream text;
    if (why.empty())
      text << std::ifstream(output).rdbuf();
    std::error_code ignored;
    std::filesystem::remove(output, ignored);
    if (!why.empty())
      throw GmshFailure(why);
    if (text.str().empty())
      throw GmshFailure("gmsh wrote no mesh");
    return text.str();
  }

  std::string
  mesh_geometry_on_one_rank(const DiscretizationSettings &settings,
                            MPI_Comm                      comm)
  {
    // (meshed, .msh text or gmsh's reason): the same on every rank.
    std::pair<bool, std::string> result;
    if (dealii::Utilities::MPI::this_mpi_process(comm) == 0)
      {
        try
          {
            result = {true,
                      mesh_geometry(settings.mesh.file,
                                    settings.dimension,
                                    settings.mesh.gmsh)};
          }
        catch (const GmshFailure &e)
          {
            result = {false, e.what()};
          }
      }
    if (dealii::Utilities::MPI::n_mpi_processes(comm) > 1)
      result = dealii::Utilities::MPI::broadcast(comm, result, 0);
    if (!result.first)
      {
        // gmsh's "'file.geo', line 5: syntax error" names our file again:
        // "file.geo:5: syntax error", a line of the .geo, not of the scene.
        const std::string quoted = "'" + settings.mesh.file + "', line ";
        std::string       reason = "'" + settings.mesh.file + "': " + result.second;
        if (result.second.rfind(quoted, 0) == 0)
          reason = settings.mesh.file + ":" +
                   result.second.substr(quoted.size());
        throw InputError(settings.file,
                         "Mesh/File",
                         "gmsh cannot mesh " + reason);
      }
    return result.second;
  }

  template <int dim>
  void
  read_geometry(const DiscretizationSettings &settings,
                MPI_Comm                      comm,
                dealii::Triangulation<dim>   &triangulation,
                CurvedCoarseCells<dim>       *curved)
  {
    const std::string mesh = mesh_geometry_on_one_rank(settings, comm);
    const std::string what = "gmsh mesh of '" + settings.mesh.file + "'";
    try
      {
        read_msh_text(mesh, triangulation, curved);
      }
    catch (const std::exception &e)
      {
        throw InputError(settings.file,
                         "Mesh/File",
                         "cannot read the " + what + ": " +
                           exception_message(e));
      }
    if (triangulation.all_reference_cells_are_hyper_cube() ||
        (triangulation.all_reference_cells_are_simplex() &&
         settings.mesh.gmsh.recombine == "none"))
      return;
    unsigned int others = 0;
    for (const auto &cell : triangulation.active_cell_iterators())
      others += cell->reference_cell().is_hyper_cube() ? 0 : 1;
    const std::string cells = dim == 2 ? "quadrilaterals" : "hexahedra";
    throw InputError(
      settings.file,
      "Mesh/File",
      "the " + what + " has " + std::to_string(others) + " of " +
        std::to_string(triangulation.n_active_cells()) + " cells that are " +
        "not " + cells + (settings.mesh.gmsh.recombine == "none" ?
                            " and some that are (a mix vbe cannot use)" :
                            " (Mesh recombine = " +
                              settings.mesh.gmsh.recombine + ")") +
        "; set Mesh recombine = subdivide for " + cells + " only");
  }

  template void
  read_geometry<2>(const DiscretizationSettings &,
                   MPI_Comm,
                   dealii::Triangulation<2> &,
                   CurvedCoarseCells<2> *);
  template void
  read_geometry<3>(const DiscretizationSettings &,
                   MPI_Comm,
                   dealii::Triangulation<3> &,
                   CurvedCoarseCells<3> *);
} // namespace vbe
