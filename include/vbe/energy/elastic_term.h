#pragma once

#include <vbe/energy/energy_term.h>
#include <vbe/material/material.h>

#include <deal.II/base/types.h>

#include <map>
#include <memory>

namespace vbe
{
  /** How the elastic tangent is made positive semi-definite. */
  enum class HessianProjection
  {
    none,
    quadrature_point,
    element
  };

  /**
   * @brief W(u) = sum over cells of the integral of psi(F), with the
   * material chosen by the cell's material id.
   */
  template <int dim>
  class ElasticTerm : public EnergyTerm<dim>
  {
  public:
    ElasticTerm(
      std::map<dealii::types::material_id, std::shared_ptr<const Material<dim>>>
                        materials,
      HessianProjection projection = HessianProjection::none);

    std::string
    name() const override
    {
      return "elastic";
    }

    void
    add_cell_contribution(const CellData<dim> &cell,
                          EvaluationLevel      level,
                          CellContribution    &out) const override;

    /** The material of a cell's id. */
    const Material<dim> &
    material(dealii::types::material_id id) const;

  private:
    std::map<dealii::types::material_id, std::shared_ptr<const Material<dim>>>
                      materials;
    HessianProjection projection;
  };
} // namespace vbe
