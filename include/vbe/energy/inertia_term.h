#pragma once

#include <vbe/energy/energy_term.h>
#include <vbe/fem/discretization.h>

#include <map>

namespace vbe
{
  /**
   * @brief 1/(2 dt^2) (u - chi)^T M (u - chi) with the consistent or the
   * row-sum lumped mass matrix, assembled cell by cell so that constrained
   * dofs (prescribed motion) couple to the free ones exactly.
   *
   * With dt = 1 and chi = 0 it is the kinetic energy 1/2 v^T M v of u = v.
   */
  template <int dim>
  class InertiaTerm : public EnergyTerm<dim>
  {
  public:
    InertiaTerm(const Discretization<dim>                    &discretization,
                std::map<dealii::types::material_id, double> densities,
                bool                                          lumped);

    std::string
    name() const override
    {
      return "inertia";
    }

    /** Sets dt and the inertial predictor chi_n for the next minimization. */
    void
    set_step(double time_step, const VectorType &predictor);

    void
    add_cell_contribution(const CellData<dim> &cell,
                          EvaluationLevel      level,
                          CellContribution    &out) const override;

    /** The density of material @p id. */
    double
    density(const dealii::types::material_id id) const
    {
      return densities.at(id);
    }

    /** 1 / dt^2 of the current step: the weight of the mass in H. */
    double
    mass_weight() const
    {
      return inverse_dt_squared;
    }

    bool
    is_lumped() const
    {
      return lumped;
    }

    /** chi_n of the current step (a ghosted vector). */
    const VectorType &
    predictor() const
    {
      return chi;
    }

    /** How often set_step() was called (a copy of chi knows when it is
     * stale). */
    unsigned long
    step_revision() const
    {
      return n_steps_set;
    }

  private:
    std::map<dealii::types::material_id, double> densities;
    bool                                         lumped;
    double                                       inverse_dt_squared = 1.0;
    VectorType                                   chi; // ghosted
    unsigned long                                n_steps_set = 0;
    // dofs_of_component[c][a]: the cell dof of component c whose shape
    // function is the scalar one a (FESystem of dim equal scalar elements).
    std::vector<std::vector<unsigned int>>       dofs_of_component;
  };
} // namespace vbe
