#pragma once

#include <vbe/energy/incremental_potential.h>

#include <memory>
#include <string>
#include <vector>

namespace vbe
{
  /**
   * @brief E(u), its condensed gradient and the feasible step of the cell
   * terms by sum factorization (FEEvaluation) instead of FEValues, for Q_p
   * on hexahedra: what the matrix-free Newton evaluates between its
   * tangent products (Davydov et al., IJNME 2020, found the FEValues
   * residual costlier than the whole linear solve at high degree).
   *
   * The elastic term calls the model per quadrature point and lane (psi,
   * P; every material), the inertia term is vectorized over the lanes, and
   * a linear term -f . u (gravity, dead loads) is kept as three vectors
   * made from its own cell contributions: f, f condensed with the
   * constraints, and the cellwise sums of |f| (its round-off scale). They
   * are remade when the term's linear_revision() changes. The terms'
   * values, the magnitude and min J are those of IncrementalPotential's
   * cell pass up to the order of the sums.
   *
   * Cell batches are visited in order on one thread (MatrixFree's own
   * loops are off with oneTBB; a second core is a second rank).
   */
  template <int dim>
  class MatrixFreeEnergy
  {
  public:
    /** Why @p terms on @p disc cannot be evaluated so, or "" if they can:
     * simplices, a quadrature that is not a tensor product, a term other
     * than one elastic, one consistent inertia and linear terms. */
    static std::string
    unsupported_reason(const Discretization<dim> &disc,
                       const std::vector<std::shared_ptr<const EnergyTerm<dim>>> &terms);

    /** Throws std::invalid_argument if unsupported_reason() is not "". */
    MatrixFreeEnergy(const Discretization<dim> &disc,
                     const std::vector<std::shared_ptr<const EnergyTerm<dim>>> &terms);
    ~MatrixFreeEnergy();

    /**
     * This rank's share of E at the owned vector @p u: value, term values,
     * magnitude and min_J over its cells (not summed over the ranks); with
     * level == gradient, @p gradient is overwritten with the condensed
     * gradient (compressed). Stops at the first infeasible point.
     */
    PotentialValue
    evaluate(const VectorType &u,
             EvaluationLevel   level,
             VectorType       *gradient) const;

    /** This rank's share of IncrementalPotential::max_feasible_step over
     * the cells (not reduced over the ranks). */
    double
    max_feasible_step(const VectorType &u,
                      const VectorType &dx,
                      double            limit) const;

  private:
    struct Data;
    std::unique_ptr<Data> data;
  };

  /** Why @p potential cannot be evaluated matrix-free (a term that couples
   * cells, or MatrixFreeEnergy::unsupported_reason), or "" if it can: the
   * rule IncrementalPotential::use_matrix_free() and the matrix-free
   * Hessian share. */
  template <int dim>
  std::string
  matrix_free_refusal(const IncrementalPotential<dim> &potential);
} // namespace vbe
