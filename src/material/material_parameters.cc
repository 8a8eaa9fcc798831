#include <vbe/material/material_parameters.h>
#include <vbe/material/material_registry.h>

#include <deal.II/base/utilities.h>

namespace vbe
{
  namespace Patterns = dealii::Patterns;

  void
  MaterialParameters::declare_parameters(dealii::ParameterHandler &prm)
  {
    prm.declare_entry("Model",
                      "neo_hookean",
                      Patterns::Selection(material_selection_pattern()),
                      "Hyperelastic energy density. " +
                        material_documentation());
    prm.declare_entry("Young's modulus",
                      "1e6",
                      Patterns::Double(0),
                      "Young's modulus E in Pa; must be positive.");
    prm.declare_entry("Poisson's ratio",
                      "0.3",
                      Patterns::Double(-1, 0.5),
                      "Poisson's ratio nu, in (-1, 0.5).");
    prm.declare_entry("Density",
                      "1000",
                      Patterns::Double(0),
                      "Mass density in kg/m^3 (reference "
                      "configuration); must be positive.");
  }

  void
  MaterialParameters::parse_parameters(dealii::ParameterHandler &prm,
                                       const ParseContext       &context,
                                       const std::string        &where)
  {
    model                    = prm.get("Model");
    // The pattern lets some damaged names through (found by fuzzing):
    // check against the registry itself, so that no name reaches
    // create_material that it does not know.
    bool known = false;
    for (const auto &m : registered_materials())
      known = known || m.name == model;
    if (!known)
      context.fail(where + "/Model", "unknown material model '" + model +
                                       "'; choose one of " +
                                       material_selection_pattern());
    constants.youngs_modulus = prm.get_double("Young's modulus");
    constants.poissons_ratio = prm.get_double("Poisson's ratio");
    constants.density        = prm.get_double("Density");
    if (!(constants.youngs_modulus > 0))
      context.fail(where + "/Young's modulus", "must be positive");
    if (!(constants.poissons_ratio < 0.5) || !(constants.poissons_ratio > -1.0))
      context.fail(where + "/Poisson's ratio",
                   "must lie in (-1, 0.5) (got " +
                     std::to_string(constants.poissons_ratio) + ")");
    if (!(constants.density > 0))
      context.fail(where + "/Density", "must be positive");
  }

  void
  MaterialsParameters::declare_parameters(
    dealii::ParameterHandler        &prm,
    const std::vector<unsigned int> &material_ids)
  {
    in_subsection(prm, "Materials", [&]() {
      prm.declare_entry("Material ids",
                        "0",
                        Patterns::List(Patterns::Integer(0, 255), 1),
                        "The material ids that the mesh uses; each one needs "
                        "a subsection 'Material <id>'. Cells of an id not "
                        "listed are an error.");
      for (const unsigned int id : material_ids)
        in_subsection(prm, "Material " + std::to_string(id), [&]() {
          MaterialParameters::declare_parameters(prm);
        });
    });
  }

  std::vector<unsigned int>
  MaterialsParameters::parse_ids_only(dealii::ParameterHandler &prm)
  {
    std::vector<unsigned int> ids;
    in_subsection(prm, "Materials", [&]() {
      ids = parse_ids<unsigned int>(prm.get("Material ids"));
    });
    return ids;
  }

  std::vector<MaterialParameters>
  MaterialsParameters::parse_parameters(dealii::ParameterHandler &prm,
                                        const ParseContext       &context)
  {
    std::vector<MaterialParameters> materials;
    in_subsection(prm, "Materials", [&]() {
      for (const auto id :
           parse_ids<dealii::types::material_id>(prm.get("Material ids")))
        {
          const std::string section = "Material " + std::to_string(id);
          MaterialParameters m;
          m.id = id;
          in_subsection(prm, section, [&]() {
            m.parse_parameters(prm, context, "Materials/" + section);
          });
          materials.push_back(m);
        }
    });
    return materials;
  }
} // namespace vbe
