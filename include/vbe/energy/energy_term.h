#pragma once

#include <deal.II/base/tensor.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/vector.h>

#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace vbe
{
  /** How much of the potential an evaluation needs. */
  enum class EvaluationLevel
  {
    value,
    gradient,
    hessian
  };

  /**
   * How the elastic tangent is made positive semi-definite: not at all,
   * per quadrature point (the dim^2 x dim^2 tangent, analytically where the
   * model has an eigensystem), or per element (the assembled cell matrix).
   */
  enum class HessianProjection
  {
    none,
    quadrature_point,
    element
  };

  /**
   * @brief What every term sees of one cell: the FE values, the local
   * displacement, and F = I + grad u at the quadrature points.
   */
  template <int dim>
  struct CellData
  {
    typename dealii::DoFHandler<dim>::active_cell_iterator cell;
    const dealii::FEValues<dim>                           *fe_values;
    const std::vector<unsigned int>                       *dof_component;
    const dealii::Vector<double>                          *local_u;
    const std::vector<dealii::Tensor<2, dim>>             *F; // per q point
    /** The step direction's cell values; only in max_feasible_step(). */
    const dealii::Vector<double>                          *local_dx = nullptr;
    HessianProjection projection = HessianProjection::none;
    /** Per-thread work space of n_dofs entries that a term may overwrite
     * (terms are shared between threads and must not keep such state). */
    dealii::Vector<double> *scratch = nullptr;
  };

  /**
   * @brief Cell-local sums of value, gradient and Hessian. feasible turns
   * false where a term is undefined (e.g. J <= 0 for Neo-Hookean); the
   * potential is then +infinity and the gradient meaningless.
   */
  struct CellContribution
  {
    double                     value    = 0.0;
    bool                       feasible = true;
    /** Sum of the absolute sizes of the pieces added to value: the scale of
     * its round-off (pieces cancel, e.g. in psi near F = I). */
    double                     magnitude = 0.0;
    dealii::Vector<double>     gradient;
    dealii::FullMatrix<double> hessian;
  };

  /**
   * @brief One physical term of the incremental potential (elastic energy,
   * inertia, gravity, ...). Terms add their cell contributions; the
   * IncrementalPotential loops over the cells once for all of them.
   */
  template <int dim>
  class EnergyTerm
  {
  public:
    virtual ~EnergyTerm() = default;

    /** Short name, used as a column of statistics.csv. */
    virtual std::string
    name() const = 0;

    /** Adds this term's share of the cell to @p out, up to @p level. */
    virtual void
    add_cell_contribution(const CellData<dim> &cell,
                          EvaluationLevel      level,
                          CellContribution    &out) const = 0;

    /**
     * Whether max_feasible_step() can return less than infinity: when no
     * term can, the potential skips the pass over the cells.
     */
    virtual bool
    restricts_steps() const
    {
      return false;
    }

    /**
     * For a term linear in u, -f . u with f independent of u (gravity,
     * dead loads): how often f has changed, so that a copy of f knows when
     * to be remade; nothing for a term that is not linear.
     */
    virtual std::optional<unsigned long>
    linear_revision() const
    {
      return std::nullopt;
    }

    /**
     * The largest a in (0, infinity] such that u + s dx stays in the
     * term's domain for all s < a, given dF = grad dx at the quadrature
     * points, where that a is below @p limit; infinity otherwise (so a
     * caller that only cuts steps below 1 lets the term skip exact work).
     * Terms defined everywhere return infinity.
     */
    virtual double
    max_feasible_step(const CellData<dim>                       &cell,
                      const std::vector<dealii::Tensor<2, dim>> &dF,
                      const double                               limit) const
    {
      (void)cell;
      (void)dF;
      (void)limit;
      return std::numeric_limits<double>::infinity();
    }
  };
} // namespace vbe
