#pragma once

#include <vbe/energy/energy_term.h>
#include <vbe/material/material.h>

#include <deal.II/base/types.h>

#include <map>
#include <memory>

namespace vbe
{
  /**
   * @brief W(u) = sum over cells of the integral of psi(F), with the
   * material chosen by the cell's material id.
   */
  template <int dim>
  class ElasticTerm : public EnergyTerm<dim>
  {
  public:
    explicit ElasticTerm(
      std::map<dealii::types::material_id, std::shared_ptr<const Material<dim>>>
        materials);

    std::string
    name() const override
    {
      return "elastic";
    }

    void
    add_cell_contribution(const CellData<dim> &cell,
                          EvaluationLevel      level,
                          CellContribution    &out) const override;

    /** True if a material of the body is undefined at J <= 0. */
    bool
    restricts_steps() const override;

    /** Keeps J > 0 at every quadrature point for models undefined at J <= 0. */
    double
    max_feasible_step(const CellData<dim>                       &cell,
                      const std::vector<dealii::Tensor<2, dim>> &dF,
                      double limit) const override;

    /** The material of a cell's id. */
    const Material<dim> &
    material(dealii::types::material_id id) const;

    /** |dP/dF at F = I| of material @p id: the stiffness scale of the
     * round-off of psi (PotentialValue::magnitude). */
    double
    stiffness(const dealii::types::material_id id) const
    {
      return modulus.at(id);
    }

    /** The model of each material id. */
    const std::map<dealii::types::material_id,
                   std::shared_ptr<const Material<dim>>> &
    models() const
    {
      return materials;
    }

  private:
    std::map<dealii::types::material_id, std::shared_ptr<const Material<dim>>>
      materials;
    /** |dP/dF at F = I| per material: the stiffness scale of round-off. */
    std::map<dealii::types::material_id, double> modulus;
  };
} // namespace vbe
