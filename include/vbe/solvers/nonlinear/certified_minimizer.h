#pragma once

#include <vbe/solvers/nonlinear/minimizer.h>
#include <vbe/solvers/nonlinear/minimum_certifier.h>

#include <memory>

namespace vbe
{
  /**
   * @brief A backend whose converged steps are certified minima: after
   * the backend converges, MinimumCertifier decides whether the Hessian is
   * positive definite; at a saddle, escape_saddle() moves along the
   * negative-curvature direction and the backend minimizes again, until
   * the point is certified, the escape budget is spent or E no longer
   * falls along that direction. The report sums the work of every
   * minimization of the step and carries the last certificate. The same
   * for every backend (Newton, KINSOL, ROL): the loop needs only E, its
   * Hessian and minimize().
   */
  template <int dim>
  class CertifiedMinimizer : public Minimizer<dim>
  {
  public:
    /** @p length_scale: the body's size; the first escape move is 1% of
     * it. */
    CertifiedMinimizer(std::unique_ptr<Minimizer<dim>>      backend,
                       std::unique_ptr<MinimumCertifier<dim>> certifier,
                       const CertificateParameters         &parameters,
                       double                               length_scale,
                       unsigned int                         max_halvings);

    MinimizerReport
    minimize(const IncrementalPotential<dim> &potential,
             VectorType                      &u,
             double                           time_step) override;

    void
    forget_reused_state() override;

  private:
    std::unique_ptr<Minimizer<dim>>        backend;
    std::unique_ptr<MinimumCertifier<dim>> certifier;
    CertificateParameters                  parameters;
    double                                 length_scale;
    unsigned int                           max_halvings;
  };
} // namespace vbe
