#include <vbe/fem/mesh_parameters.h>

#include <deal.II/base/utilities.h>

#include <filesystem>

namespace vbe
{
  namespace Patterns = dealii::Patterns;

  void
  MeshParameters::declare_parameters(dealii::ParameterHandler &prm,
                                     const unsigned int        dimension)
  {
    in_subsection(prm, "Mesh", [&]() {
      prm.declare_entry("Source",
                        "generator",
                        Patterns::Selection("generator|file"),
                        "Where the coarse mesh comes from: a deal.II "
                        "GridGenerator function ('generator') or a gmsh "
                        ".msh file ('file'). gmsh physical surfaces become "
                        "boundary ids, physical volumes material ids.");
      prm.declare_entry("Generator",
                        "subdivided_hyper_rectangle",
                        Patterns::Anything(),
                        "Name of the deal.II GridGenerator function, used "
                        "when Source = generator.");
      prm.declare_entry(
        "Generator arguments",
        dimension == 2 ? "10, 1 : 0, 0 : 1, 0.1 : true" :
                         "10, 1, 1 : 0, 0, 0 : 1, 0.1, 0.1 : true",
        Patterns::Anything(),
        "Arguments of the generator, ':' between arguments and ',' inside "
        "points, as in GridGenerator::generate_from_name_and_arguments. For "
        "subdivided_hyper_rectangle: repetitions : lower corner : upper "
        "corner : colorize (true gives boundary ids 0..2*dim-1 for the faces "
        "x=min, x=max, y=min, ...). The default is a 1 x 0.1 (x 0.1) bar in the "
        "scene's dimension.");
      prm.declare_entry("File",
                        "",
                        Patterns::FileName(),
                        "gmsh mesh file (Source = file), relative to the "
                        "folder of the scene file: quadrilaterals/hexahedra "
                        "(Transfinite + Recombine in the .geo) or "
                        "triangles/tetrahedra, not a mix of them. Simplices get "
                        "FE_SimplexP elements on a fully distributed mesh.");
      prm.declare_entry(
        "Cell type",
        "hypercube",
        Patterns::Selection("hypercube|simplex"),
        "Cells of a generated mesh (Source = generator): 'hypercube' keeps "
        "the generator's quadrilaterals/hexahedra, 'simplex' splits each "
        "into 8 triangles (2D) or 24 tetrahedra (3D) with the same boundary "
        "and material ids. A gmsh file's own cells decide for it.");
      prm.declare_entry(
        "Material regions",
        "",
        Patterns::Anything(),
        "Assign material ids by region: entries 'id : lower corner : upper "
        "corner' separated by ';'; a cell whose centre lies in the box gets "
        "the id (later entries win). Generated meshes start with material id "
        "0 everywhere; gmsh meshes with their physical volume ids.");
      prm.declare_entry("Global refinements",
                        "0",
                        Patterns::Integer(0, 40),
                        "Number of uniform refinements of the coarse mesh "
                        "(each splits a cell into 2^dim). Bounded by the "
                        "memory estimate (Discretization / Memory limit), "
                        "not by a fixed number.");
    });
  }

  namespace
  {
    // "id : lower corner : upper corner" -> region, or throws naming it.
    MeshParameters::MaterialRegion
    parse_region(const std::string &text, const ParseContext &context)
    {
      const auto parts = dealii::Utilities::split_string_list(text, ':');
      MeshParameters::MaterialRegion r;
      bool ok = parts.size() == 3;
      try
        {
          if (ok)
            {
              r.id    = dealii::Utilities::string_to_int(parts[0]);
              r.lower = parse_doubles(parts[1]);
              r.upper = parse_doubles(parts[2]);
              ok      = r.lower.size() == context.dimension &&
                   r.upper.size() == context.dimension && r.id <= 255;
            }
        }
      catch (const std::exception &)
        {
          ok = false;
        }
      if (!ok)
        {
          const std::string d = std::to_string(context.dimension);
          context.fail("Mesh/Material regions",
                       "'" + text + "' is not 'id : " + d + " numbers : " +
                         d + " numbers'");
        }
      return r;
    }
  } // namespace

  void
  MeshParameters::parse_parameters(dealii::ParameterHandler &prm,
                                   const ParseContext       &context)
  {
    std::string regions;
    in_subsection(prm, "Mesh", [&]() {
      source              = prm.get("Source");
      generator_name      = prm.get("Generator");
      generator_arguments = prm.get("Generator arguments");
      file                = prm.get("File");
      simplex_generator   = prm.get("Cell type") == "simplex";
      global_refinements  = prm.get_integer("Global refinements");
      regions             = prm.get("Material regions");
    });
    material_regions.clear();
    for (const auto &region : dealii::Utilities::split_string_list(regions, ';'))
      material_regions.push_back(parse_region(region, context));
    if (source == "file")
      {
        if (file.empty())
          context.fail("Mesh/File", "is empty but Source = file");
        file = resolve_scene_path(context.file, file);
        if (!std::filesystem::is_regular_file(file))
          context.fail("Mesh/File", "mesh file '" + file + "' does not exist");
      }
  }
} // namespace vbe
