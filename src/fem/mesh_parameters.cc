#include <vbe/fem/mesh_parameters.h>

#include <deal.II/base/utilities.h>

#include <cctype>
#include <cmath>
#include <filesystem>
#include <set>

namespace vbe
{
  namespace Patterns = dealii::Patterns;

  namespace
  {
    // Mesh/Bodies; its documentation is the reference of the syntax.
    void
    declare_bodies(dealii::ParameterHandler &prm)
    {
      prm.declare_entry(
        "Bodies",
        "",
        Patterns::Anything(),
        "Several generated bodies in one mesh (Source = generator), e.g. "
        "bodies that meet by contact: entries separated by ';', each "
        "'generator(arguments) rotate(degrees[, axis_x, axis_y, axis_z]) "
        "shift(x, y[, z]) material(id) flat()', where rotate, shift, "
        "material and flat may be left out (no rotation, no shift, material "
        "id 0, curved). "
        "'generator(arguments)' is a deal.II GridGenerator name with the "
        "text that Generator arguments would hold for it: ':' between "
        "arguments, ',' inside points, every argument written, the optional "
        "ones too. Example: 'hyper_ball(0, 0, 0 : 0.5 : false) "
        "shift(-0.6, 0, 0) material(1); hyper_ball(0, 0, 0 : 0.5 : false) "
        "shift(0.6, 0, 0) material(2)'. Each body is generated, all its "
        "cells get its material id (listed in Materials/Material ids), it "
        "is rotated about the origin (2D: by the angle; 3D: about the "
        "axis), then moved by its shift (one number per dimension), and the "
        "bodies "
        "are merged into one mesh that keeps each body's boundary ids (with "
        "colorize every body has the same face ids). Bodies must not touch: "
        "two bodies that share a vertex are an error naming both by their "
        "place in the list (from 1); overlap without a shared vertex is "
        "left to the contact checks. Generator and Generator arguments are "
        "ignored when Bodies is set; Cell type and Material regions apply to "
        "the merged mesh. Each body keeps its generator's manifolds, "
        "rotated and shifted with it, so a ball refines (and, with "
        "Discretization/Geometry = curved, maps) onto its sphere as it "
        "would alone; flat() drops them: its coarse cells are the body's "
        "shape and refinement splits them flat (a polyhedral ball). Empty: "
        "the one body of Generator and Generator arguments.");
    }

    // The entries of a geometry that gmsh meshes at run time
    // (src/fem/gmsh_mesher.cc; doc/meshes.md).
    void
    declare_gmsh_entries(dealii::ParameterHandler &prm)
    {
      const std::string geometry_only =
        " Only for a geometry File (.geo, .step, ...); a .msh is read as "
        "it is.";
      prm.declare_entry(
        "Mesh size",
        "0",
        Patterns::Double(0),
        "Largest element size gmsh makes (its Mesh.MeshSizeMax, in the "
        "units of the geometry: metres unless the scene's lengths are "
        "others). 0: the sizes the geometry gives (its points' sizes, "
        "Transfinite counts), which a positive value caps but never "
        "coarsens; Transfinite curves keep their counts." +
          geometry_only);
      prm.declare_entry(
        "Mesh element order",
        "1",
        Patterns::Integer(1, 2),
        "Order of gmsh's elements (Mesh.ElementOrder): 1, straight-sided "
        "cells; 2, curved cells (quad9, hex27, tri6, tet10), each cell's "
        "nodes read as its map, which refinement keeps (doc/meshes.md, "
        "'Curved geometry')." +
          geometry_only);
      prm.declare_entry(
        "Mesh recombine",
        "none",
        Patterns::Selection("none|recombine|subdivide"),
        "Quadrilaterals/hexahedra from gmsh (the p4est mesh holds no "
        "others): 'none' keeps the geometry's cells (simplices, or the "
        "quadrilaterals/hexahedra its Recombine/Transfinite commands ask "
        "for); 'recombine' pairs triangles into quadrilaterals of the same "
        "size (Mesh.RecombineAll = 1, Blossom; in 3D also "
        "Mesh.Recombine3DAll = 1, which gmsh 4.8 rarely turns into "
        "hexahedra), an error if gmsh leaves other cells; 'subdivide' "
        "splits every cell into quadrilaterals (2D: a triangle into 3) or "
        "hexahedra (3D: a tetrahedron into 4), always all-quadrilateral/"
        "all-hexahedral, cells about half the size (Mesh."
        "SubdivisionAlgorithm = 1 or 2)." +
          geometry_only);
      prm.declare_entry(
        "Mesh algorithm",
        "default",
        Patterns::Selection("default|meshadapt|automatic|delaunay|"
                            "frontal_delaunay|bamg|frontal_delaunay_quads|"
                            "packing_parallelograms"),
        "gmsh's algorithm for surfaces (2D scenes and the faces of 3D "
        "volumes; Mesh.Algorithm 1, 2, 5, 6, 7, 8, 9 in the order "
        "listed). 'default': the geometry's choice, else gmsh's "
        "(frontal_delaunay)." +
          geometry_only);
      prm.declare_entry(
        "Mesh volume algorithm",
        "default",
        Patterns::Selection("default|delaunay|frontal|mmg3d"),
        "gmsh's algorithm for volumes (3D; Mesh.Algorithm3D 1, 4, 7 in the "
        "order listed; frontal needs a gmsh built with Netgen, Debian's is "
        "not; HXT is left out: gmsh 4.8's HXT numbers its nodes "
        "differently from run to run, and a resumed run must remake the "
        "same mesh). 'default': the geometry's choice, else gmsh's "
        "(delaunay)." +
          geometry_only);
      prm.declare_entry(
        "Geometry numbers",
        "",
        Patterns::Anything(),
        "Constants of a .geo set before it is read, as gmsh -setnumber: "
        "'name = value' entries separated by ';', e.g. 'N = 32' for a .geo "
        "that reads 'If (!Exists(N)) N = 16; EndIf'. Empty: the .geo's "
        "own values." +
          geometry_only);
    }
  } // namespace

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
                        "file ('file': a .msh, or a geometry that gmsh "
                        "meshes at run time). gmsh physical surfaces become "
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
                        "gmsh file (Source = file), relative to the "
                        "folder of the scene file: a mesh (.msh, formats "
                        "2.2 and 4.1) or a geometry that gmsh meshes at run "
                        "time on one rank with the Mesh size, Mesh "
                        "recombine, Mesh algorithm ... entries (.geo, "
                        ".step/.stp, .brep, .iges/.igs). Its cells: "
                        "quadrilaterals/hexahedra (Transfinite + Recombine "
                        "in the .geo, or Mesh recombine) or "
                        "triangles/tetrahedra, not a mix of them. Simplices "
                        "get FE_SimplexP elements on a fully distributed "
                        "mesh.");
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
      declare_bodies(prm);
      declare_gmsh_entries(prm);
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

    // One call 'name(inside)' of a body's text.
    struct Call
    {
      std::string name, inside;
    };

    // "hyper_ball(0, 0 : 1) shift(1, 0)" -> its calls in order; the
    // parentheses are counted, so arguments may hold their own.
    std::vector<Call>
    split_calls(const std::string &text, std::string &why)
    {
      std::vector<Call> calls;
      std::size_t       at         = 0;
      const auto        skip_space = [&]() {
        while (at < text.size() &&
               std::isspace(static_cast<unsigned char>(text[at])))
          ++at;
      };
      for (skip_space(); at < text.size(); skip_space())
        {
          const std::size_t begin = at;
          while (at < text.size() &&
                 (std::isalnum(static_cast<unsigned char>(text[at])) ||
                  text[at] == '_'))
            ++at;
          Call call{text.substr(begin, at - begin), ""};
          skip_space();
          if (call.name.empty() || at == text.size() || text[at] != '(')
            {
              why = "expected 'name(...)' at '" + text.substr(begin) + "'";
              return {};
            }
          const std::size_t open  = at;
          unsigned int      depth = 0;
          for (; at < text.size(); ++at)
            if (text[at] == '(')
              ++depth;
            else if (text[at] == ')' && --depth == 0)
              break;
          if (at == text.size())
            {
              why = "the '(' after '" + call.name + "' is not closed";
              return {};
            }
          call.inside =
              dealii::Utilities::trim(text.substr(open + 1, at - open - 1));
          calls.push_back(call);
          ++at;
        }
      return calls;
    }

    // The numbers of @p call, finite and @p count of them; "" or why not.
    std::string
    parse_numbers(const Call          &call,
                  const std::size_t    count,
                  const std::string   &what,
                  std::vector<double> &numbers)
    {
      const std::string written = call.name + "(" + call.inside + ")";
      try
        {
          numbers = parse_doubles(call.inside);
        }
      catch (const std::exception &)
        {
          return written + " is not " + what;
        }
      for (const double x : numbers)
        if (!std::isfinite(x))
          return written + " is not " + what + " (finite)";
      if (numbers.size() != count)
        return written + " has " + std::to_string(numbers.size()) +
               " numbers, not " + what;
      return "";
    }

    // shift(...), rotate(...) and material(...) of a body into @p body; ""
    // or the reason they are wrong.
    std::string
    parse_body_options(const std::vector<Call> &calls,
                       const ParseContext      &context,
                       MeshParameters::Body    &body)
    {
      const std::string     dimension = std::to_string(context.dimension);
      std::set<std::string> seen;
      for (std::size_t c = 1; c < calls.size(); ++c)
        {
          const Call       &call    = calls[c];
          const std::string written = call.name + "(" + call.inside + ")";
          if (call.name != "shift" && call.name != "material" &&
              call.name != "rotate" && call.name != "flat")
            return "'" + written +
                   "' is none of rotate(...), shift(...), material(...), "
                   "flat()";
          if (!seen.insert(call.name).second)
            return call.name + "(...) is given twice";
          if (call.name == "flat")
            {
              if (!call.inside.empty())
                return written + " takes nothing inside: flat()";
              body.flat = true;
            }
          else if (call.name == "shift")
            {
              const std::string why =
                parse_numbers(call,
                              context.dimension,
                              dimension + " numbers",
                              body.shift);
              if (!why.empty())
                return why;
            }
          else if (call.name == "rotate")
            {
              const bool        plane = context.dimension == 2;
              const std::string why   = parse_numbers(
                call,
                plane ? 1 : 4,
                plane ? "one angle in degrees" :
                        "an angle in degrees and an axis (4 numbers)",
                body.rotation);
              if (!why.empty())
                return why;
              if (!plane && body.rotation[1] == 0 && body.rotation[2] == 0 &&
                  body.rotation[3] == 0)
                return written + " has a zero axis";
            }
          else
            {
              int id = -1;
              try
                {
                  id = dealii::Utilities::string_to_int(call.inside);
                }
              catch (const std::exception &)
                {
                }
              if (id < 0 || id > 255)
                return written + " is not a material id 0..255";
              body.material_id = static_cast<unsigned int>(id);
            }
        }
      return "";
    }

    // Body @p index (from 1) of Mesh/Bodies, or throws naming it.
    MeshParameters::Body
    parse_body(const std::string  &text,
               const unsigned int  index,
               const ParseContext &context)
    {
      MeshParameters::Body body;
      body.text = text;
      std::string why;
      const auto  calls = split_calls(text, why);
      if (text.empty())
        why = "is empty";
      else if (why.empty() &&
               (calls[0].name == "shift" || calls[0].name == "material" ||
                calls[0].name == "rotate" || calls[0].name == "flat"))
        why = "starts with " + calls[0].name + "(...), not with a generator";
      if (why.empty())
        why = parse_body_options(calls, context, body);
      if (!why.empty())
        context.fail("Mesh/Bodies",
                     "body " + std::to_string(index) + " '" + text + "': " +
                         why + " (a body is 'generator(arguments) [rotate(" +
                         (context.dimension == 2 ? "degrees" :
                                                   "degrees, ax, ay, az") +
                         ")] [shift(" +
                         (context.dimension == 2 ? "x, y" : "x, y, z") +
                         ")] [material(id)] [flat()]')");
      body.generator_name      = calls[0].name;
      body.generator_arguments = calls[0].inside;
      return body;
    }

    std::string
    lower_case(std::string text)
    {
      for (char &c : text)
        c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      return text;
    }

    // Geometry numbers: "N = 32; h = 0.1" -> (name, value) pairs, or
    // throws naming the entry.
    std::vector<std::pair<std::string, double>>
    parse_geometry_numbers(const std::string  &text,
                           const ParseContext &context)
    {
      std::vector<std::pair<std::string, double>> numbers;
      for (const auto &item : dealii::Utilities::split_string_list(text, ';'))
        {
          const auto   equals = item.find('=');
          std::string  name   = dealii::Utilities::trim(item.substr(0, equals));
          const bool   named  = !name.empty() && std::isalpha(
                                  static_cast<unsigned char>(name[0]));
          bool         ok     = equals != std::string::npos && named;
          for (const char c : name)
            ok = ok && (std::isalnum(static_cast<unsigned char>(c)) ||
                        c == '_' || c == '.');
          double value = 0;
          try
            {
              value = ok ? dealii::Utilities::string_to_double(
                             dealii::Utilities::trim(item.substr(equals + 1))) :
                           0;
            }
          catch (const std::exception &)
            {
              ok = false;
            }
          if (!ok || !std::isfinite(value))
            context.fail("Mesh/Geometry numbers",
                         "'" + item +
                           "' is not 'name = number' (entries separated by "
                           "';', e.g. 'N = 32')");
          numbers.emplace_back(name, value);
        }
      return numbers;
    }

    // Mesh/File is a .msh or a geometry; the meshing entries are for a
    // geometry only, so that a setting is never ignored silently.
    void
    check_file_kind(const MeshParameters &mesh, const ParseContext &context)
    {
      const std::string extension =
        std::filesystem::path(mesh.file).extension().string();
      const bool geometry = is_gmsh_geometry(mesh.file);
      if (!geometry && lower_case(extension) != ".msh")
        context.fail("Mesh/File",
                     "'" + mesh.file + "' is neither a gmsh mesh (.msh) "
                     "nor a geometry that gmsh meshes (.geo, .step, .stp, "
                     ".brep, .iges, .igs)");
      if (geometry)
        return;
      const MeshParameters::GmshMeshing defaults;
      const auto &g = mesh.gmsh;
      for (const auto &[entry, set] :
           std::vector<std::pair<std::string, bool>>{
             {"Mesh size", g.mesh_size != defaults.mesh_size},
             {"Mesh recombine", g.recombine != defaults.recombine},
             {"Mesh algorithm", g.algorithm != defaults.algorithm},
             {"Mesh volume algorithm",
              g.volume_algorithm != defaults.volume_algorithm},
             {"Geometry numbers", !g.numbers.empty()}})
        if (set)
          context.fail("Mesh/" + entry,
                       "is set but Mesh/File '" + mesh.file +
                         "' is a mesh, read as it is; the entry is for a "
                         "geometry (.geo, .step, ...) that gmsh meshes");
    }
  } // namespace

  bool
  is_gmsh_geometry(const std::string &file)
  {
    const std::string extension =
      lower_case(std::filesystem::path(file).extension().string());
    for (const char *geometry :
         {".geo", ".step", ".stp", ".brep", ".iges", ".igs"})
      if (extension == geometry)
        return true;
    return false;
  }

  void
  MeshParameters::parse_parameters(dealii::ParameterHandler &prm,
                                   const ParseContext       &context)
  {
    std::string regions, bodies_text, numbers_text;
    in_subsection(prm, "Mesh", [&]() {
      source              = prm.get("Source");
      generator_name      = prm.get("Generator");
      generator_arguments = prm.get("Generator arguments");
      file                = prm.get("File");
      simplex_generator   = prm.get("Cell type") == "simplex";
      global_refinements  = prm.get_integer("Global refinements");
      regions             = prm.get("Material regions");
      bodies_text         = prm.get("Bodies");
      gmsh.mesh_size        = prm.get_double("Mesh size");
      gmsh.element_order    = prm.get_integer("Mesh element order");
      gmsh.recombine        = prm.get("Mesh recombine");
      gmsh.algorithm        = prm.get("Mesh algorithm");
      gmsh.volume_algorithm = prm.get("Mesh volume algorithm");
      numbers_text          = prm.get("Geometry numbers");
    });
    gmsh.numbers = parse_geometry_numbers(numbers_text, context);
    material_regions.clear();
    for (const auto &region : dealii::Utilities::split_string_list(regions, ';'))
      material_regions.push_back(parse_region(region, context));
    // Bodies are generated; a gmsh file holds its own bodies.
    if (source == "file" && !dealii::Utilities::trim(bodies_text).empty())
      context.fail("Mesh/Bodies",
                   "is set but Source = file; bodies are generated, set "
                   "Source = generator or leave Bodies empty");
    bodies.clear();
    for (const auto &body :
         dealii::Utilities::split_string_list(bodies_text, ';'))
      bodies.push_back(parse_body(
          dealii::Utilities::trim(body), bodies.size() + 1, context));
    if (source == "file")
      {
        if (file.empty())
          context.fail("Mesh/File", "is empty but Source = file");
        file = resolve_scene_path(context.file, file);
        if (!std::filesystem::is_regular_file(file))
          context.fail("Mesh/File", "mesh file '" + file + "' does not exist");
        check_file_kind(*this, context);
      }
  }
} // namespace vbe
