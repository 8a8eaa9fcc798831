#pragma once

#include <vbe/energy/incremental_potential.h>
#include <vbe/solvers/linear/linear_solver.h>
#include <vbe/solvers/nonlinear/certificate_parameters.h>

#include <deal.II/base/timer.h>

#include <limits>
#include <memory>
#include <string>

namespace vbe
{
  /** Whether a point is a minimum of E: the answer of MinimumCertifier. */
  struct MinimumCertificate
  {
    std::string method; // "inertia" or "eigensolver"
    /** Negative eigenvalues of H on the free dofs: exact by inertia; by
     * the eigensolver those of its computed ones below -threshold (0 only
     * if it converged). -1: undecided. */
    int          negative_eigenvalues = -1;
    /** Of H v = lambda M v; NaN: not computed. */
    double       smallest_eigenvalue = std::numeric_limits<double>::quiet_NaN();
    /** Eigenvalues above -threshold count as non-negative: round-off of H
     * (1e-12 of |H| / |M|, the scale of the pencil's largest eigenvalues). */
    double       threshold            = 0.0;
    unsigned int eigensolver_iterations = 0;
    /** M-normalized eigenvector of the smallest eigenvalue (constrained
     * entries zero), when it is negative and a direction was asked for. */
    VectorType   direction;
    bool         has_direction = false;
    std::string  message; // why undecided

    bool
    saddle() const
    {
      return negative_eigenvalues > 0;
    }
  };

  /**
   * @brief Decides whether a converged iterate is a minimum of E_n: the
   * Hessian (exact, not projected) positive definite on the free dofs.
   *
   * 'inertia': MUMPS' LDL^T of H counts its negative pivots, which by
   * Sylvester's law of inertia are its negative eigenvalues (INFOG(12)),
   * exactly and at the cost of one factorization. 'eigensolver': LOBPCG
   * for the smallest eigenvalues of the pencil (H, M), preconditioned by
   * the scene's linear solver set up on the projected Hessian (positive
   * definite, close to H). 'auto': inertia with a direct solver,
   * eigensolver otherwise. A negative-curvature direction, when asked
   * for, always comes from the eigensolver (with inertia, only once the
   * count is positive).
   */
  template <int dim>
  class MinimumCertifier
  {
  public:
    /** @p linear: the scene's resolved linear solver; @p mass_matrix: M
     * of the pencil, with the Hessian's constraints. */
    MinimumCertifier(const CertificateParameters  &parameters,
                     const LinearSolverParameters &linear,
                     MultigridData                 multigrid,
                     const MatrixType             &mass_matrix,
                     dealii::TimerOutput          *timer = nullptr);
    ~MinimumCertifier();

    MinimumCertificate
    certify(const IncrementalPotential<dim> &potential,
            const VectorType                &u,
            bool                             want_direction);

    /** Drops the matrices' patterns and the solvers' state (a resumed run
     * starts as a fresh one). */
    void
    forget_reused_state();

  private:
    /** Count by MUMPS' inertia of the assembled hessian. */
    void
    count_by_inertia(MinimumCertificate &certificate);

    /** LOBPCG on (hessian, M); @p count: whether its values decide the
     * count (eigensolver method) or only give the direction. */
    void
    solve_eigenproblem(const IncrementalPotential<dim> &potential,
                       const VectorType                &u,
                       bool                             count,
                       MinimumCertificate              &certificate);

    CertificateParameters                 parameters;
    LinearSolverParameters                linear;
    MultigridData                         multigrid;
    const MatrixType                     &mass_matrix;
    dealii::TimerOutput                  *timer;
    MatrixType                            hessian, projected;
    bool                                  matrices_ready = false;
    // The last eigenvectors: the next LOBPCG's start (a step's modes are
    // close to the last step's); dropped by forget_reused_state().
    std::vector<VectorType>               last_vectors;
    std::unique_ptr<LinearSolver>         inertia_solver, preconditioner;
  };
} // namespace vbe
