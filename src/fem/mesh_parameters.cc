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
        "shift(x, y[, z]) material(id)', where rotate, shift and material "
        "may be left out (no rotation, no shift, material id 0). "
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
        "the merged mesh. The merged mesh has no curved manifolds: "
        "refinement splits a curved body's cells (hyper_ball) flat. Empty: "
        "the one body of Generator and Generator arguments.");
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
      declare_bodies(prm);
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
              call.name != "rotate")
            return "'" + written +
                   "' is none of rotate(...), shift(...), material(...)";
          if (!seen.insert(call.name).second)
            return call.name + "(...) is given twice";
          if (call.name == "shift")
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
                calls[0].name == "rotate"))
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
                         ")] [material(id)]')");
      body.generator_name      = calls[0].name;
      body.generator_arguments = calls[0].inside;
      return body;
    }
  } // namespace

  void
  MeshParameters::parse_parameters(dealii::ParameterHandler &prm,
                                   const ParseContext       &context)
  {
    std::string regions, bodies_text;
    in_subsection(prm, "Mesh", [&]() {
      source              = prm.get("Source");
      generator_name      = prm.get("Generator");
      generator_arguments = prm.get("Generator arguments");
      file                = prm.get("File");
      simplex_generator   = prm.get("Cell type") == "simplex";
      global_refinements  = prm.get_integer("Global refinements");
      regions             = prm.get("Material regions");
      bodies_text         = prm.get("Bodies");
    });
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
      }
  }
} // namespace vbe
