#include <vbe/base/input_error.h>
#include <vbe/fem/gmsh_mesher.h>
#include <vbe/fem/mesh_bodies.h>
#include <vbe/fem/mesh_factory.h>
#include <vbe/fem/mesh_manifolds.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/utilities.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_in.h>
#include <deal.II/grid/grid_tools.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <regex>
#include <set>
#include <sstream>

namespace vbe
{

  namespace
  {
    // The cells a subdivided generator would make, before it makes them
    // (a typo in the repetitions must not exhaust memory); 0 if unknown.
    double
    generated_cells(const std::string &name,
                    const std::string &arguments,
                    const unsigned int dim)
    {
      if (name != "subdivided_hyper_rectangle" && name != "subdivided_hyper_cube")
        return 0;
      const auto fields = dealii::Utilities::split_string_list(arguments, ':');
      if (fields.empty())
        return 0;
      double cells = 1;
      for (const auto &r : dealii::Utilities::split_string_list(fields[0], ','))
        cells *= std::max(1.0, std::abs(std::atof(r.c_str())));
      return name == "subdivided_hyper_cube" ? std::pow(cells, dim) : cells;
    }

    // One GridGenerator call; its errors name @p entry, the reason after
    // @p what ("" for Mesh/Generator, "body 2 '...': " for Mesh/Bodies).
    template <int dim>
    void
    call_generator(const std::string          &file,
                   const std::string          &entry,
                   const std::string          &what,
                   const std::string          &name,
                   const std::string          &arguments,
                   dealii::Triangulation<dim> &generated)
    {
      if (generated_cells(name, arguments, dim) > 1e7)
        throw InputError(file,
                         entry,
                         what +
                           "the repetitions make more than 1e7 coarse cells; "
                           "make big meshes with Mesh/Global refinements, "
                           "which the memory estimate checks before refining");
      try
        {
          dealii::GridGenerator::generate_from_name_and_arguments(generated,
                                                                  name,
                                                                  arguments);
        }
      catch (const std::exception &e)
        {
          throw InputError(file,
                           entry,
                           what + "generator '" + name +
                             "' failed: " + exception_message(e));
        }
      // Some generators do nothing in a dimension deal.II 9.4 does not
      // implement for them (subdivided_cylinder in 2D), instead of failing.
      if (generated.n_active_cells() == 0)
        throw InputError(file,
                         entry,
                         what + "generator '" + name + "' made no cells in " +
                           std::to_string(dim) +
                           "D (deal.II does not implement it there)");
    }

    // Mesh/Bodies: each body generated, of its material, placed (rotated,
    // shifted, its manifolds with it); then merged into one coarse mesh.
    template <int dim>
    void
    generate_bodies(const DiscretizationSettings &settings,
                    dealii::Triangulation<dim>   &merged)
    {
      const auto &bodies = settings.mesh.bodies;
      std::vector<std::unique_ptr<dealii::Triangulation<dim>>> made;
      std::vector<const dealii::Triangulation<dim> *>          parts;
      std::vector<BodyManifold<dim>>                           manifolds;
      dealii::types::manifold_id                               next_manifold_id = 0;
      for (std::size_t b = 0; b < bodies.size(); ++b)
        {
          made.push_back(std::make_unique<dealii::Triangulation<dim>>());
          call_generator(settings.file,
                         "Mesh/Bodies",
                         "body " + std::to_string(b + 1) + " '" +
                           bodies[b].text + "': ",
                         bodies[b].generator_name,
                         bodies[b].generator_arguments,
                         *made.back());
          for (const auto &cell : made.back()->active_cell_iterators())
            cell->set_material_id(bodies[b].material_id);
          place_body(bodies[b], *made.back(), next_manifold_id, manifolds);
          parts.push_back(made.back().get());
        }
      merge_bodies(settings, parts, std::move(manifolds), merged);
    }

    template <int dim>
    void
    generate(const DiscretizationSettings &settings, dealii::Triangulation<dim> &triangulation)
    {
      dealii::Triangulation<dim> generated;
      if (settings.mesh.bodies.empty())
        {
          call_generator(settings.file,
                         "Mesh/Generator arguments",
                         "",
                         settings.mesh.generator_name,
                         settings.mesh.generator_arguments,
                         generated);
          for (const auto &cell : generated.active_cell_iterators())
            cell->set_material_id(0); // colorize would number octants
        }
      else
        generate_bodies(settings, generated);
      if (settings.mesh.simplex_generator)
        dealii::GridGenerator::convert_hypercube_to_simplex_mesh(generated,
                                                                 triangulation);
      else
        triangulation.copy_triangulation(generated);
      bind_manifolds_to(triangulation); // generated is gone after this
    }

    // The node and element counts a .msh declares must fit in the file:
    // deal.II reserves memory for them before it reads a line, so a
    // corrupted count (1e9 nodes in a 30 kB file) would exhaust memory
    // instead of failing. Every node or element takes more than 4 bytes.
    void
    check_gmsh_counts(const DiscretizationSettings &settings)
    {
      std::ifstream in(settings.mesh.file, std::ios::binary);
      in.seekg(0, std::ios::end);
      const double bytes = std::max<double>(0, static_cast<double>(in.tellg()));
      in.seekg(0);
      std::string line;
      bool        version_4 = false;
      while (std::getline(in, line))
        {
          if (line.rfind("$MeshFormat", 0) == 0 && std::getline(in, line))
            version_4 = line.rfind("4", 0) == 0;
          if (line.rfind("$Nodes", 0) != 0 && line.rfind("$Elements", 0) != 0)
            continue;
          const std::string section = line.substr(1, line.find_last_not_of("\r") );
          if (!std::getline(in, line))
            return;
          std::istringstream counts(line);
          double             declared = 0;
          if (version_4)
            counts >> declared; // number of entity blocks
          counts >> declared;   // 2.2: the count; 4.x: nodes or elements
          if (declared > bytes / 4)
            throw InputError(settings.file,
                             "Mesh/File",
                             "gmsh mesh '" + settings.mesh.file + "': its $" +
                               section + " section declares '" + line +
                               "', more than its " +
                               std::to_string(static_cast<long long>(bytes)) +
                               " bytes can hold (truncated or corrupted)");
        }
    }

    template <int dim>
    void
    read_gmsh(const DiscretizationSettings &settings,
              dealii::Triangulation<dim>   &triangulation,
              CurvedCoarseCells<dim>       *curved)
    {
      check_gmsh_counts(settings);
      try
        {
          std::ifstream      in(settings.mesh.file, std::ios::binary);
          std::ostringstream text;
          text << in.rdbuf();
          read_msh_text(text.str(), triangulation, curved);
        }
      catch (const std::exception &e)
        {
          throw InputError(settings.file,
                           "Mesh/File",
                           "cannot read gmsh mesh '" + settings.mesh.file +
                             "': " + exception_message(e));
        }
      // Prisms, pyramids and mixed meshes would need an hp::FECollection.
      if (!triangulation.all_reference_cells_are_hyper_cube() &&
          !triangulation.all_reference_cells_are_simplex())
        throw InputError(settings.file,
                         "Mesh/File",
                         "gmsh mesh '" + settings.mesh.file +
                           "' has prisms, pyramids or a mix of cell types; "
                           "vbe reads meshes of quadrilaterals/hexahedra or "
                           "of triangles/tetrahedra");
    }
  } // namespace

  template <int dim>
  void
  create_coarse_mesh(const DiscretizationSettings &settings,
                     dealii::Triangulation<dim>   &triangulation,
                     MPI_Comm                      comm,
                     CurvedCoarseCells<dim>       *curved)
  {
    const std::string &file = settings.file;
    if (settings.mesh.source == "generator")
      generate(settings, triangulation);
    else if (is_gmsh_geometry(settings.mesh.file))
      read_geometry(settings, comm, triangulation, curved); // gmsh_mesher.cc
    else
      read_gmsh(settings, triangulation, curved);
    for (const auto &region : settings.mesh.material_regions)
      for (const auto &cell : triangulation.cell_iterators_on_level(0))
        {
          const auto centre = cell->center();
          bool       inside = true;
          for (unsigned int d = 0; d < dim; ++d)
            inside = inside && centre[d] >= region.lower[d] &&
                     centre[d] <= region.upper[d];
          if (inside)
            cell->set_material_id(region.id);
        }
    if (triangulation.n_global_active_cells() == 0)
      throw InputError(file, "Mesh", "the mesh has no cells");

    // Boundary and material ids live on the coarse mesh and are inherited
    // by refinement, so they are checked before refining.
    std::set<dealii::types::boundary_id> boundary_ids;
    std::set<dealii::types::material_id> material_ids;
    for (const auto &cell : triangulation.cell_iterators_on_level(0))
      {
        material_ids.insert(cell->material_id());
        for (const auto &face : cell->face_iterators())
          if (face->at_boundary())
            boundary_ids.insert(face->boundary_id());
      }
    const auto check_boundary = [&](const auto &ids, const std::string &entry) {
      for (const auto id : ids)
        if (boundary_ids.count(id) == 0)
          {
            std::string known;
            for (const auto b : boundary_ids)
              known += (known.empty() ? "" : ", ") + std::to_string(b);
            throw InputError(file,
                             entry,
                             "boundary id " + std::to_string(id) +
                               " does not exist in the mesh (it has " + known +
                               ")");
          }
    };
    check_boundary(settings.boundary.clamped_ids,
                   "Boundary conditions/Clamped boundary ids");
    check_boundary(settings.boundary.prescribed_ids,
                   "Boundary conditions/Prescribed boundary ids");
    for (const auto &named : settings.other_boundary_ids)
      check_boundary(named.ids, named.entry);
    for (const auto id : material_ids)
      if (std::find(settings.defined_material_ids.begin(),
                    settings.defined_material_ids.end(),
                    id) == settings.defined_material_ids.end())
        throw InputError(file,
                         "Materials/Material ids",
                         "the mesh has cells of material id " +
                           std::to_string(id) + ", which is not listed");
  }

  template void
  create_coarse_mesh<2>(const DiscretizationSettings &,
                        dealii::Triangulation<2> &,
                        MPI_Comm,
                        CurvedCoarseCells<2> *);
  template void
  create_coarse_mesh<3>(const DiscretizationSettings &,
                        dealii::Triangulation<3> &,
                        MPI_Comm,
                        CurvedCoarseCells<3> *);
} // namespace vbe
