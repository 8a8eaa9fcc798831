#pragma once

#include <vbe/material/material.h>
#include <vbe/base/parameter_tools.h>

#include <deal.II/base/types.h>

#include <string>
#include <vector>

namespace vbe
{
  /** Subsection "Material <id>": the model and constants of one id. */
  struct MaterialParameters
  {
    dealii::types::material_id id = 0;
    std::string                model;
    ElasticConstants           constants;

    /** Declares the entries of one "Material <id>" in the current
     * subsection (the model menu comes from the material registry). */
    static void
    declare_parameters(dealii::ParameterHandler &prm);

    /** Reads the current subsection; @p where names it in errors. */
    void
    parse_parameters(dealii::ParameterHandler &prm,
                     const ParseContext       &context,
                     const std::string        &where);
  };

  /**
   * Section "Materials": the list of ids and one "Material <id>" subsection
   * for each of @p material_ids (the ids are known only after a first pass
   * over the file, see Scene::from_file).
   */
  struct MaterialsParameters
  {
    static void
    declare_parameters(dealii::ParameterHandler       &prm,
                       const std::vector<unsigned int> &material_ids);

    /** The listed ids, without parsing their subsections (first pass). */
    static std::vector<unsigned int>
    parse_ids_only(dealii::ParameterHandler &prm);

    /** Every listed material, checked. */
    static std::vector<MaterialParameters>
    parse_parameters(dealii::ParameterHandler &prm, const ParseContext &context);
  };
} // namespace vbe
