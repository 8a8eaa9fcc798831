#pragma once

#include <vbe/energy/energy_term.h>
#include <vbe/energy/time_dependent_term.h>
#include <vbe/fem/discretization.h>

#include <deal.II/base/function_parser.h>
#include <deal.II/base/types.h>
#include <deal.II/fe/fe_values.h>

#include <string>
#include <vector>

namespace vbe
{
  /**
   * @brief A load that does not follow the deformation: its potential is
   * -f(t) . u, linear in u, with f assembled once per time (not per
   * evaluation) and kept per cell. The Hessian contribution is zero.
   */
  template <int dim>
  class DeadLoadTerm : public EnergyTerm<dim>, public TimeDependentTerm<dim>
  {
  public:
    std::string
    name() const override
    {
      return term_name;
    }

    /** Makes f = f(@p time); a load that does not depend on t keeps f. Not
     * to be called while the potential is being evaluated. */
    void
    set_time(double time) override;

    void
    add_cell_contribution(const CellData<dim> &cell,
                          EvaluationLevel      level,
                          CellContribution    &out) const override;

    /** Linear; changes with each set_time() of a time-dependent load. */
    std::optional<unsigned long>
    linear_revision() const override
    {
      return revision;
    }

  protected:
    DeadLoadTerm(const Discretization<dim> &discretization,
                 std::string                name,
                 bool                       time_dependent);

    /** Assembles f(t) of every owned cell (the derived constructor's call:
     * a base constructor cannot reach the derived local_load). */
    void
    assemble(double time);

    /** Writes the cell's load vector at @p time into @p local (zeroed,
     * n_dofs entries); false when the cell carries no load. */
    virtual bool
    local_load(const typename dealii::DoFHandler<dim>::active_cell_iterator &cell,
               double                  time,
               dealii::Vector<double> &local) = 0;

    const Discretization<dim> &disc;

  private:
    std::string term_name;
    bool        time_dependent;
    /** f on each cell, by active cell index; empty where there is none. */
    std::vector<dealii::Vector<double>> cell_loads;
    unsigned long                       revision = 0;
  };

  /** @brief -int b(X, t) . u dV: a body force density in N/m^3. */
  template <int dim>
  class BodyForceTerm : public DeadLoadTerm<dim>
  {
  public:
    /** @p expressions: dim muparser expressions in x, y[, z], t. */
    BodyForceTerm(const Discretization<dim> &discretization,
                  const std::string         &expressions,
                  bool                       time_dependent);

  protected:
    bool
    local_load(const typename dealii::DoFHandler<dim>::active_cell_iterator &cell,
               double                  time,
               dealii::Vector<double> &local) override;

  private:
    dealii::FunctionParser<dim> density;
    dealii::FEValues<dim>       fe_values;
  };

  /**
   * @brief -int t(X, t) . u dA over boundary faces: a dead traction, or a
   * dead pressure p with t = -p N along the reference outward normal N.
   */
  template <int dim>
  class SurfaceLoadTerm : public DeadLoadTerm<dim>
  {
  public:
    enum class Kind
    {
      traction, // dim expressions
      pressure  // one expression
    };

    SurfaceLoadTerm(const Discretization<dim>               &discretization,
                    Kind                                     kind,
                    std::vector<dealii::types::boundary_id>  boundary_ids,
                    const std::string                       &expressions,
                    bool                                     time_dependent);

  protected:
    bool
    local_load(const typename dealii::DoFHandler<dim>::active_cell_iterator &cell,
               double                  time,
               dealii::Vector<double> &local) override;

  private:
    Kind                                    kind;
    std::vector<dealii::types::boundary_id> boundary_ids;
    dealii::FunctionParser<dim>             load;
    dealii::FEFaceValues<dim>               fe_face_values;
  };
} // namespace vbe
