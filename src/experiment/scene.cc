#include <vbe/base/declared_names.h>
#include <vbe/base/input_error.h>
#include <vbe/experiment/scene.h>

#include <array>

#include <deal.II/base/utilities.h>

#include <fstream>
#include <regex>
#include <set>
#include <sstream>

namespace vbe
{
  using dealii::ParameterHandler;

  std::string
  exception_message(const std::exception &e)
  {
    std::ostringstream info;
    if (const auto *d = dynamic_cast<const dealii::ExceptionBase *>(&e))
      d->print_info(info); // the reason only, not where deal.II threw
    else
      info << e.what();
    // deal.II exception texts span several lines; a user wants one.
    std::string out = std::regex_replace(info.str(), std::regex("\\s+"), " ");
    while (!out.empty() && out.back() == ' ')
      out.pop_back();
    while (!out.empty() && out.front() == ' ')
      out.erase(0, 1);
    return out;
  }

  // Adding a section: a struct with declare_parameters / parse_parameters
  // in its module's header, one member here, one line in each function.
  void
  Scene::declare_parameters(ParameterHandler                &prm,
                            const std::vector<unsigned int> &material_ids,
                            const unsigned int               dimension)
  {
    prm.declare_entry("Dimension",
                      "3",
                      dealii::Patterns::Integer(2, 3),
                      "Space dimension of the scene: 2 (plane strain) or 3.");
    MeshParameters::declare_parameters(prm, dimension);
    DiscretizationParameters::declare_parameters(prm);
    MaterialsParameters::declare_parameters(prm, material_ids);
    BoundaryParameters::declare_parameters(prm, dimension);
    LoadParameters::declare_parameters(prm, dimension);
    ContactParameters::declare_parameters(prm);
    InitialConditionParameters::declare_parameters(prm, dimension);
    TimeParameters::declare_parameters(prm);
    NonlinearSolverParameters::declare_parameters(prm);
    LinearSolverParameters::declare_parameters(prm);
    ComparisonParameters::declare_parameters(prm);
    SweepParameters::declare_parameters(prm);
    OutputParameters::declare_parameters(prm);
  }

  void
  Scene::parse_parameters(ParameterHandler &prm)
  {
    dimension = prm.get_integer("Dimension");
    const ParseContext context{file, dimension};
    mesh.parse_parameters(prm, context);
    discretization.parse_parameters(prm, context);
    materials = MaterialsParameters::parse_parameters(prm, context);
    boundary.parse_parameters(prm, context);
    loads.parse_parameters(prm, context);
    contact.parse_parameters(prm, context);
    initial.parse_parameters(prm, context);
    time.parse_parameters(prm, context);
    nonlinear.parse_parameters(prm, context);
    linear.parse_parameters(prm, context);
    comparison.parse_parameters(prm, context);
    sweep.parse_parameters(prm, context);
    output.parse_parameters(prm, context);
    // Expressions last, so that the cheap checks report first.
    boundary.check_expressions(context);
    initial.check_expressions(context);
    loads.check_expressions(context);
    contact.check_expressions(context);
    output.check_expressions(context);
  }

  namespace
  {
    // Applies "A/B/Entry=value" to a parsed ParameterHandler.
    void
    apply_override(ParameterHandler  &prm,
                   const std::string &file_name,
                   const std::string &assignment)
    {
      const auto equal = assignment.find('=');
      if (equal == std::string::npos)
        throw InputError(file_name,
                         "--set " + assignment,
                         "expected Subsection/Entry=value");
      auto path = dealii::Utilities::split_string_list(
        assignment.substr(0, equal), '/');
      const std::string value =
        dealii::Utilities::trim(assignment.substr(equal + 1));
      const std::string entry = path.back();
      path.pop_back();
      unsigned int depth = 0;
      try
        {
          for (const auto &section : path)
            {
              prm.enter_subsection(section);
              ++depth;
            }
          prm.set(entry, value);
        }
      catch (const std::exception &e)
        {
          for (; depth > 0; --depth)
            prm.leave_subsection();
          throw InputError(file_name,
                           "--set " + assignment,
                           exception_message(e));
        }
      for (; depth > 0; --depth)
        prm.leave_subsection();
    }

    std::string
    read_file(const std::string &file_name)
    {
      std::ifstream in(file_name);
      if (!in)
        throw InputError(file_name, "", "cannot open the scene file");
      std::ostringstream contents;
      contents << in.rdbuf();
      return contents.str();
    }

    /** What pass 2 declares from: the material ids and the dimension. */
    struct SceneShape
    {
      std::vector<unsigned int> material_ids;
      unsigned int              dimension = 3;
    };

    // Pass 1: which material subsections exist, and the dimension that
    // the defaults follow. Unknown entries are skipped here and caught by
    // the strict second pass.
    SceneShape
    shape_of(const std::string              &file_name,
             const std::vector<std::string> &overrides)
    {
      ParameterHandler prm;
      Scene::declare_parameters(prm, {});
      prm.parse_input(file_name, "", true);
      for (const auto &o : overrides)
        if (o.rfind("Materials/Material ids", 0) == 0 ||
            o.rfind("Dimension", 0) == 0)
          apply_override(prm, file_name, o);
      SceneShape shape;
      shape.material_ids = MaterialsParameters::parse_ids_only(prm);
      shape.dimension    = prm.get_integer("Dimension");
      const auto &ids    = shape.material_ids;
      const std::set<unsigned int> unique(ids.begin(), ids.end());
      if (unique.size() != ids.size())
        throw InputError(file_name, "Materials/Material ids", "lists an id twice");
      return shape;
    }

    // The copy in the output folder must reproduce the run.
    std::string
    effective_input(const std::string              &file_name,
                    const std::vector<std::string> &overrides,
                    const ParameterHandler         &prm)
    {
      std::ostringstream effective;
      effective << "# " << file_name << " with";
      for (const auto &o : overrides)
        effective << " --set '" << o << "'";
      effective << "\n";
      prm.print_parameters(effective, ParameterHandler::ShortPRM);
      return effective.str();
    }

    // The scene's relative paths, resolved from its folder, as set lines
    // after the text: the copy in the output folder then means the same
    // files wherever it is (its own folder is another).
    std::string
    pinned_paths(ParameterHandler &prm, const Scene &scene)
    {
      const std::vector<std::array<std::string, 3>> paths = {
        {"Mesh", "File", scene.mesh.file},
        {"Output", "Directory", scene.output.directory},
        {"Comparison", "Directory", scene.comparison.directory},
        {"Sweep", "Directory", scene.sweep.directory}};
      std::ostringstream block;
      for (const auto &[section, entry, resolved] : paths)
        {
          std::string raw;
          in_subsection(prm, section, [&]() { raw = prm.get(entry); });
          if (raw != resolved)
            block << "subsection " << section << "\n  set " << entry << " = "
                  << resolved << "\nend\n";
        }
      const std::string text = block.str();
      return text.empty() ? text :
                            "\n# vbe: the relative paths above, resolved from "
                            "the scene's folder\n" + text;
    }
  } // namespace

  Scene
  Scene::from_file(const std::string              &file_name,
                   const std::vector<std::string> &overrides)
  {
    Scene scene;
    scene.file = file_name;
    scene.text = read_file(file_name);
    try
      {
        const SceneShape shape = shape_of(file_name, overrides);
        // Pass 2: strict.
        ParameterHandler prm;
        declare_parameters(prm, shape.material_ids, shape.dimension);
        // A misspelled name gets the nearest declared one as a suggestion.
        check_declared_names(file_name, scene.text, prm);
        prm.parse_input(file_name, "", false);
        for (const auto &o : overrides)
          apply_override(prm, file_name, o);
        scene.parse_parameters(prm);
        std::ostringstream settings;
        prm.print_parameters(settings, ParameterHandler::ShortPRM);
        scene.settings = settings.str();
        if (!overrides.empty())
          scene.text = effective_input(file_name, overrides, prm);
        scene.text += pinned_paths(prm, scene);
      }
    catch (const InputError &)
      {
        throw;
      }
    catch (const std::exception &e)
      {
        throw InputError(file_name, "", exception_message(e));
      }
    return scene;
  }

  DiscretizationSettings
  discretization_settings(const Scene &scene)
  {
    DiscretizationSettings s;
    s.file               = scene.file;
    s.dimension          = scene.dimension;
    s.mesh               = scene.mesh;
    s.discretization     = scene.discretization;
    s.boundary           = scene.boundary;
    s.other_boundary_ids = {
      {"Loads/Traction/Boundary ids", scene.loads.traction.boundary_ids},
      {"Loads/Pressure/Boundary ids", scene.loads.pressure.boundary_ids},
      {"Contact/Boundary ids", scene.contact.boundary_ids}};
    s.defined_material_ids.clear();
    for (const auto &m : scene.materials)
      s.defined_material_ids.push_back(m.id);
    // The memory estimate's solver: matrix-free Newton holds no Hessian.
    s.linear_solver = scene.linear.matrix_free == "on" ? "matrix_free" :
                                                          scene.linear.solver;
    s.replicated_contact_surface = scene.contact.between_surfaces();
    return s;
  }

  const MaterialParameters &
  Scene::material(const dealii::types::material_id id) const
  {
    for (const auto &m : materials)
      if (m.id == id)
        return m;
    throw InputError(file,
                     "Materials/Material ids",
                     "the mesh has cells of material id " +
                       std::to_string(id) + ", which is not listed");
  }
} // namespace vbe
