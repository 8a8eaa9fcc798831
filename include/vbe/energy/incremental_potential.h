#pragma once

#include <vbe/energy/energy_term.h>
#include <vbe/energy/global_energy_term.h>
#include <vbe/energy/local_assembly_indices.h>
#include <vbe/fem/discretization.h>

#include <deal.II/base/timer.h>

#include <limits>
#include <memory>
#include <vector>

namespace vbe
{
  /** The result of one evaluation of the potential. */
  struct PotentialValue
  {
    double              value    = 0.0; // +infinity where infeasible
    bool                feasible = true;
    std::vector<double> term_values;    // cell terms, then global terms
    double              min_J = 0.0;    // over all quadrature points
    double              magnitude = 0.0; // round-off scale of value
  };

  template <int dim>
  class MatrixFreeEnergy;

  /**
   * @brief E(u) = sum of the terms a scene declares: the cell terms in one
   * pass over the locally owned cells, then the global terms (contact
   * between surface primitives). The gradient and Hessian are condensed
   * with the homogeneous constraints: constrained rows are zero in the
   * gradient and identity-like in the Hessian, so Newton updates keep the
   * boundary values of the iterate.
   *
   * A global term's Hessian entries may lie outside the Hessian's pattern:
   * evaluate() then reinitializes the matrix with the cells' couplings and
   * the terms' couplings() (a new sparsity, which solvers recognise by
   * MatrixIdentity) and counts it in pattern_rebuilds().
   */
  template <int dim>
  class IncrementalPotential
  {
  public:
    explicit IncrementalPotential(const Discretization<dim> &discretization);
    ~IncrementalPotential();

    void
    add_term(std::shared_ptr<const EnergyTerm<dim>> term);

    void
    add_global_term(std::shared_ptr<const GlobalEnergyTerm<dim>> term);

    const std::vector<std::shared_ptr<const EnergyTerm<dim>>> &
    terms() const
    {
      return energy_terms;
    }

    /**
     * From now on, values, gradients and feasible steps of the cell terms
     * by sum factorization (MatrixFreeEnergy); Hessians are still
     * assembled with FEValues. Throws std::invalid_argument where the terms
     * or cells do not allow it or a term couples cells. Terms are not to
     * be added after this.
     */
    void
    use_matrix_free();

    bool
    uses_matrix_free() const
    {
      return matrix_free_energy != nullptr;
    }

    /** Whether any term couples dofs across cells (contact pairs). */
    bool
    has_global_terms() const
    {
      return !global_terms.empty();
    }

    /** Times the global terms (their evaluations, the Hessian's widened
     * pattern, their part of max_feasible_step: broad phase, narrow phase,
     * CCD, pair assembly) in the section "surface contact" of @p timer,
     * nested in the minimizer's "assembly" and "line search"; nullptr: not
     * timed. */
    void
    time_global_terms(dealii::TimerOutput *timer)
    {
      global_timer = timer;
    }

    /** How often evaluate() gave a Hessian a wider pattern. */
    unsigned int
    pattern_rebuilds() const
    {
      return n_pattern_rebuilds;
    }

    /**
     * Evaluates E at @p u (an owned vector). With level >= gradient,
     * @p gradient is overwritten; with level == hessian, @p hessian too.
     */
    PotentialValue
    evaluate(const VectorType &u,
             EvaluationLevel   level,
             VectorType       *gradient   = nullptr,
             MatrixType       *hessian    = nullptr,
             HessianProjection projection = HessianProjection::none) const;

    /**
     * The largest a such that u + s dx is feasible for every term at every
     * quadrature point for all s < a, if it is below @p limit; infinity if
     * no term restricts the step below @p limit.
     */
    double
    max_feasible_step(const VectorType &u,
                      const VectorType &dx,
                      double            limit =
                        std::numeric_limits<double>::infinity()) const;

    /** E(u) only: the line search's call. */
    double
    value(const VectorType &u) const
    {
      return evaluate(u, EvaluationLevel::value).value;
    }

    const Discretization<dim> &
    discretization() const
    {
      return disc;
    }

  private:
    /** The global terms at u, into @p result; before the cell pass, so
     * that a Hessian that lacks their entries is widened first. */
    std::vector<GlobalContribution>
    evaluate_global_terms(const VectorType &u,
                          EvaluationLevel   level,
                          MatrixType       *hessian,
                          HessianProjection projection) const;

    /** Adds the global terms' rows to the gradient and Hessian, compresses
     * them, and their values to the ranks' sum @p result. */
    PotentialValue
    add_global_terms(const std::vector<GlobalContribution> &global,
                     PotentialValue                          result,
                     VectorType                             *gradient,
                     MatrixType                             *hessian) const;

    const Discretization<dim>                           &disc;
    std::vector<std::shared_ptr<const EnergyTerm<dim>>>  energy_terms;
    std::vector<std::shared_ptr<const GlobalEnergyTerm<dim>>> global_terms;
    mutable unsigned int                                 n_pattern_rebuilds = 0;
    dealii::TimerOutput                                 *global_timer = nullptr;
    /** @p to = @p from, @p to made a ghosted vector first if empty. */
    void
    copy_ghosted(const VectorType &from, VectorType &to) const;

    mutable VectorType                                   ghosted_u;
    mutable VectorType                                   ghosted_dx;
    mutable LocalAssemblyIndices<dim>                    local_indices;
    std::unique_ptr<const MatrixFreeEnergy<dim>>         matrix_free_energy;
  };
} // namespace vbe
