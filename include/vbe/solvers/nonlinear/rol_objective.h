#pragma once

#include <vbe/solvers/linear/linear_solver.h>
#include <vbe/solvers/nonlinear/minimizer.h>

#include <deal.II/optimization/rol/vector_adaptor.h>

#include <ROL_Objective.hpp>

#include <limits>
#include <string>
#include <vector>

namespace vbe
{
  /**
   * deal.II's ROL adaptor, with reductions over all ranks (the adaptor's
   * own reduce() is local to each rank) and clones of this type.
   */
  class RolVector : public dealii::Rol::VectorAdaptor<VectorType>
  {
    using Base = dealii::Rol::VectorAdaptor<VectorType>;

  public:
    explicit RolVector(const Teuchos::RCP<VectorType> &vector)
      : Base(vector)
    {}

    /** A RolVector on a copy of the vector. */
    Teuchos::RCP<ROL::Vector<double>>
    clone() const override;

    /** The adaptor's reduction of each rank, reduced over all ranks. */
    double
    reduce(const ROL::Elementwise::ReductionOp<double> &op) const override;
  };

  /** What the objective counts for the report. */
  struct ObjectiveCounts
  {
    unsigned int energy_evaluations  = 0;
    unsigned int hessian_evaluations = 0;
    unsigned int hessian_products    = 0;
    unsigned int solver_iterations   = 0;
    unsigned int infeasible_trials   = 0;
    unsigned int projected_fallbacks = 0;
    unsigned int accepted_steps      = 0;
  };

  /**
   * @brief f(x) = (E(x) - E_0) / S for ROL, with the Hessian, its solver
   * (for precond and invHessVec) and an evaluation cache (ROL asks for the
   * value and then the gradient at the same point).
   *
   * See RolMinimizer for why f is shifted and scaled, and for what a
   * refused (infeasible) trial point and a projected fallback are.
   */
  template <int dim>
  class PotentialObjective : public ROL::Objective<double>
  {
  public:
    /** What the objective works with; the pointers outlive it. */
    struct Setup
    {
      const IncrementalPotential<dim> *potential;
      HessianProjection                projection;
      bool                             projected_solver_matrix;
      MatrixType                      *hessian;
      MatrixType                      *solver_matrix;
      bool                            *solver_matrix_ready; // allocated
      LinearSolver                    *solver;
      double                           krylov_tolerance;
      std::string                      method; // for the iteration log
      dealii::TimerOutput             *timer;
    };

    /** @p start_value and @p start_gradient: E and grad E at @p start,
     * which the caller has evaluated already. */
    PotentialObjective(const Setup          &setup,
                       const VectorType     &start,
                       const PotentialValue &start_value,
                       const VectorType     &start_gradient,
                       const double          scale);

    /** f at @p x (+inf where x is refused). */
    double
    value(const ROL::Vector<double> &x, double &) override;

    /** grad f at @p x. */
    void
    gradient(ROL::Vector<double> &g, const ROL::Vector<double> &x,
             double &) override;

    /** The Hessian of f at @p x times @p v (zero at constrained dofs). */
    void
    hessVec(ROL::Vector<double> &hv, const ROL::Vector<double> &v,
            const ROL::Vector<double> &x, double &) override;

    /** The Linear solver section's solve with the Hessian at @p x. */
    void
    invHessVec(ROL::Vector<double> &hv, const ROL::Vector<double> &v,
               const ROL::Vector<double> &x, double &) override;

    /** One application of the Linear solver section's preconditioner. */
    void
    precond(ROL::Vector<double> &pv, const ROL::Vector<double> &v,
            const ROL::Vector<double> &x, double &) override;

    /** Follows ROL's iterates: an accepted one is a step of the history. */
    void
    update(const ROL::Vector<double> &x, ROL::UpdateType type,
           int) override;

    /** The last iterate ROL accepted. */
    const VectorType &
    accepted_point() const
    {
      return accepted;
    }

    /** The line-search factor of the last accepted step (ROL's state
     * knows it; the status test, which sees that state, passes it on). */
    void
    set_step_length(const double alpha)
    {
      if (!history.empty())
        history.back().step_length = alpha;
    }

    /** E and grad E at @p point from the cache, if it holds them. */
    bool
    gradient_at(const VectorType &point, PotentialValue &value,
                VectorType &gradient);

    /** The round-off band of f at the accepted iterate (Newton's:
     * 100 eps times the summed size of E's pieces). */
    double
    accepted_noise() const
    {
      return 100 * std::numeric_limits<double>::epsilon() *
             accepted_magnitude;
    }

    /** max |dx| of the last accepted step (0 before any). */
    double last_step = 0.0;
    ObjectiveCounts              counts;
    std::vector<IterationRecord> history;

  private:
    /** x with its hanging-node values recomputed from the free ones. */
    void
    displacement_of(const ROL::Vector<double> &x, VectorType &out);

    /** @p v with its constrained entries zeroed. */
    void
    zero_constrained(VectorType &v) const;

    /** Whether the cache holds f and grad f at @p point. */
    bool
    cached_at(const VectorType &point);

    /** f and grad f at @p point into the cache (refused if infeasible). */
    void
    evaluate_at(const VectorType &point);

    /** The cache's entry for a refused point: f = +inf, grad f = NaN. */
    void
    refuse();

    /** Whether @p a and @p b are the same vector, bit for bit. */
    bool
    same(const VectorType &a, const VectorType &b);

    /** The Hessian at @p point, unless it is there already. */
    void
    assemble_hessian(const VectorType &point);

    /** The linear solver set up at @p point, unless it is already. */
    void
    set_up_solver(const VectorType &point);

    /** @p out = the solver's inverse (or one preconditioner application,
     * if @p one_cycle) at @p x on @p v, for f. */
    void
    apply_inverse(ROL::Vector<double> &out, const ROL::Vector<double> &v,
                  const ROL::Vector<double> &x, const bool one_cycle);

    const Setup                s;
    const Discretization<dim> &disc;
    const VectorType           start;
    const double               start_energy, scale;
    std::vector<dealii::types::global_dof_index> constrained;
    VectorType accepted, cached_point, cached_gradient, hessian_point,
      solver_point, work, trial;
    double cached_value  = 0.0, cached_magnitude = 1.0;
    double accepted_magnitude = 1.0;
    bool   cache_valid   = false;
    bool   hessian_ready = false;
    bool   solver_ready  = false;
    bool   projected     = s.projected_solver_matrix;
    unsigned int products_since_setup = 0;
    // Hessian products and solver iterations at the last accept.
    unsigned int linear_work_at_accept = 0;
  };
} // namespace vbe
