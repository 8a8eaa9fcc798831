#pragma once

#include <vbe/energy/energy_term.h>
#include <vbe/fem/discretization.h>

#include <deal.II/lac/full_matrix.h>

#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace vbe
{
  /**
   * @brief What a global term adds at u. The value is the same on every
   * rank (added once, not summed over ranks); the gradient and Hessian
   * entries are this rank's owned rows only.
   */
  struct GlobalContribution
  {
    double value     = 0.0;
    bool   feasible  = true;
    double magnitude = 0.0; // round-off scale of value
    /** (owned dof, value) to add to the gradient. */
    std::vector<std::pair<dealii::types::global_dof_index, double>> gradient;
    /** A dense block of the Hessian on a few dofs: rows not owned or
     * constrained, and constrained columns, are marked invalid. */
    struct Block
    {
      std::vector<dealii::types::global_dof_index> rows, columns;
      dealii::FullMatrix<double>                   values;
    };
    std::vector<Block> hessian;
  };

  /**
   * @brief A term of the incremental potential that couples dofs of
   * different cells and bodies, evaluated on the global vectors rather than
   * cell by cell: contact between surface primitives. Its Hessian entries
   * lie outside the cells' sparsity, so it names the couplings the
   * pattern must hold; IncrementalPotential widens a Hessian's pattern when
   * an evaluation needs an entry it lacks. All calls are collective.
   */
  template <int dim>
  class GlobalEnergyTerm
  {
  public:
    using Coupling = std::pair<dealii::types::global_dof_index,
                               dealii::types::global_dof_index>;

    virtual ~GlobalEnergyTerm() = default;

    /** Short name, used as a column of statistics.csv. */
    virtual std::string
    name() const = 0;

    /** With a @p projection other than none, the Hessian blocks are
     * made positive semi-definite. */
    virtual GlobalContribution
    evaluate(const VectorType &u,
             EvaluationLevel   level,
             HessianProjection projection) const = 0;

    /** The (owned row, column) entries a Hessian near @p u needs, with a
     * margin so that the next iterates rarely need more. */
    virtual std::vector<Coupling>
    couplings(const VectorType &u) const = 0;

    /** As EnergyTerm::max_feasible_step, for the step u + s dx. */
    virtual double
    max_feasible_step(const VectorType &u,
                      const VectorType &dx,
                      double            limit) const = 0;
  };

  /** Adds @p c into the owned rows of @p gradient and @p hessian (either
   * may be nullptr); before compress(). */
  void
  add_contribution(const GlobalContribution &c,
                   VectorType               *gradient,
                   MatrixType               *hessian);

  /** Whether the pattern of @p hessian holds every entry of the blocks of
   * @p c on this rank (not collective). */
  bool
  pattern_holds(const GlobalContribution &c, const MatrixType &hessian);
} // namespace vbe
