#pragma once

#include <vbe/energy/energy_term.h>

#include <deal.II/base/tensor.h>
#include <deal.II/base/types.h>

#include <map>

namespace vbe
{
  /** @brief -integral of rho g . u: the work of gravity (a linear term). */
  template <int dim>
  class GravityTerm : public EnergyTerm<dim>
  {
  public:
    GravityTerm(const dealii::Tensor<1, dim>                &gravity,
                std::map<dealii::types::material_id, double> densities);

    std::string
    name() const override
    {
      return "gravity";
    }

    void
    add_cell_contribution(const CellData<dim> &cell,
                          EvaluationLevel      level,
                          CellContribution    &out) const override;

    /** Linear, with f constant. */
    std::optional<unsigned long>
    linear_revision() const override
    {
      return 0;
    }

  private:
    dealii::Tensor<1, dim>                       gravity;
    std::map<dealii::types::material_id, double> densities;
  };
} // namespace vbe
