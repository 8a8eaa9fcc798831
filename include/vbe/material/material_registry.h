#pragma once

#include <vbe/material/material.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace vbe
{
  /**
   * @brief One registered material model: its name, a one-line description
   * (formula and source) shown by `vbe parameters`, and factories.
   */
  struct MaterialInfo
  {
    std::string name;
    std::string description;
    std::function<std::unique_ptr<Material<2>>(const ElasticConstants &)>
      create_2d;
    std::function<std::unique_ptr<Material<3>>(const ElasticConstants &)>
      create_3d;
  };

  /** Every registered model, in the order shown to users. */
  const std::vector<MaterialInfo> &
  registered_materials();

  /** "a|b|c": the names of all models, for a Patterns::Selection. */
  std::string
  material_selection_pattern();

  /** A multi-line text listing every model with its description. */
  std::string
  material_documentation();

  /** Creates the model called @p name; throws std::invalid_argument if unknown. */
  template <int dim>
  std::unique_ptr<Material<dim>>
  create_material(const std::string &name, const ElasticConstants &constants);

} // namespace vbe
