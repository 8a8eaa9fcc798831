#include <vbe/material/decoupled_neo_hookean.h>
#include <vbe/material/fixed_corotated.h>
#include <vbe/material/linear_elastic.h>
#include <vbe/material/material_registry.h>
#include <vbe/material/neo_hookean.h>
#include <vbe/material/st_venant_kirchhoff.h>
#include <vbe/material/stable_neo_hookean.h>

#include <sstream>
#include <stdexcept>

namespace vbe
{
  namespace
  {
    template <template <int> class Model>
    MaterialInfo
    make_info(const std::string &name, const std::string &description)
    {
      return {name,
              description,
              [](const ElasticConstants &c) {
                return std::unique_ptr<Material<2>>(new Model<2>(c));
              },
              [](const ElasticConstants &c) {
                return std::unique_ptr<Material<3>>(new Model<3>(c));
              }};
    }
  } // namespace

  const std::vector<MaterialInfo> &
  registered_materials()
  {
    static const std::vector<MaterialInfo> models = {
      make_info<LinearElastic>(
        "linear",
        "small-strain linear elasticity, psi = mu eps:eps + lambda/2 "
        "tr(eps)^2, eps = sym(F - I) (e.g. Hughes, The Finite Element "
        "Method); defined for J <= 0, not rotation invariant"),
      make_info<StVenantKirchhoff>(
        "stvk",
        "St. Venant-Kirchhoff, psi = mu E:E + lambda/2 tr(E)^2, "
        "E = (F^T F - I)/2 (e.g. Bonet & Wood); defined for J <= 0"),
      make_info<NeoHookean>(
        "neo_hookean",
        "compressible Neo-Hookean, psi = mu/2 (I_C - 3) - mu ln J + "
        "lambda/2 (ln J)^2 (e.g. Bonet & Wood); undefined for J <= 0"),
      make_info<StableNeoHookean>(
        "stable_neo_hookean",
        "stable Neo-Hookean, psi = mu'/2 (I_C - 3) + lambda'/2 (J - alpha)^2 "
        "- mu'/2 ln(I_C + 1) - psi_0, alpha = 1 + 3 mu'/(4 lambda'), "
        "mu' = 4/3 mu, lambda' = lambda + 5/6 mu (Smith, de Goes, Kim 2018); "
        "defined for J <= 0, analytic projected tangent"),
      make_info<FixedCorotated>(
        "fixed_corotated",
        "fixed corotated, psi = mu |F - R|^2 + lambda/2 (J - 1)^2, R from the "
        "inversion-safe SVD (Stomakhin et al. 2012); defined for J <= 0, "
        "analytic projected tangent (Kim & Eberle 2022)"),
      make_info<DecoupledNeoHookean>(
        "decoupled_neo_hookean",
        "Neo-Hookean with isochoric-volumetric split, psi = mu/2 "
        "(J^(-2/3) I_C - 3) + kappa/4 (J^2 - 1 - 2 ln J), kappa = lambda + "
        "2/3 mu (the compressible form of deal.II's step-44 and code "
        "gallery quasi-static finite strain example); undefined for J <= 0"),
    };
    return models;
  }

  std::string
  material_selection_pattern()
  {
    std::string pattern;
    for (const auto &m : registered_materials())
      pattern += (pattern.empty() ? "" : "|") + m.name;
    return pattern;
  }

  std::string
  material_documentation()
  {
    std::ostringstream out;
    for (const auto &m : registered_materials())
      out << "'" << m.name << "': " << m.description << ". ";
    return out.str();
  }

  template <int dim>
  std::unique_ptr<Material<dim>>
  create_material(const std::string &name, const ElasticConstants &constants)
  {
    for (const auto &m : registered_materials())
      if (m.name == name)
        {
          if constexpr (dim == 2)
            return m.create_2d(constants);
          else
            return m.create_3d(constants);
        }
    throw std::invalid_argument("unknown material model '" + name +
                                "'; choose one of " +
                                material_selection_pattern());
  }

  template std::unique_ptr<Material<2>>
  create_material<2>(const std::string &, const ElasticConstants &);
  template std::unique_ptr<Material<3>>
  create_material<3>(const std::string &, const ElasticConstants &);
} // namespace vbe
