#pragma once

#include <vbe/material/isotropic_tools.h>
#include <vbe/material/material.h>

namespace vbe
{
  /**
   * @brief Stable Neo-Hookean of Smith, de Goes, Kim (2018), "Stable
   * Neo-Hookean Flesh Simulation", ACM TOG 37(2), eq. (14) with the
   * log(I_C + 1) term:
   *
   *   psi = mu'/2 (I_C - 3) + lambda'/2 (J - alpha)^2
   *         - mu'/2 log(I_C + 1) - psi_0,
   *   alpha = 1 + mu'/lambda' - mu'/(4 lambda') = 1 + 3 mu' / (4 lambda'),
   *
   * where psi_0 = lambda'/2 (1 - alpha)^2 - mu'/2 log 4 makes psi(I) = 0 and
   * alpha makes P(I) = 0. Defined and smooth for every F (J enters only
   * polynomially; I_C + 1 >= 1).
   *
   * Lamé reparametrisation (the paper's Sec. 3.4, derived here): expanding
   * psi to second order about F = I + H gives
   *   psi ~ 3 mu'/4 eps:eps + (lambda'/2 - 5 mu'/16) tr(eps)^2,
   * so the small-strain limit equals `linear` with the user's (mu, lambda) iff
   *   mu' = 4/3 mu,   lambda' = lambda + 5/6 mu.
   * 2D is the plane-strain restriction (F_33 = 1, I_C = tr(C_2d) + 1,
   * J = det F_2d); the restriction of the 3D expansion to in-plane H is the
   * same formula, so the same mu', lambda', alpha hold in 2D.
   *
   * The projected tangent uses the paper's eigensystem: twist/flip
   * eigenvalues mu'(1 - 1/(I_C + 1)) +- lambda'(J - alpha) sigma_k
   * (sigma_k = 1 in 2D) and the dim x dim scaling block, diagonalised
   * numerically (Eigen).
   */
  template <int dim>
  class StableNeoHookean : public Material<dim>
  {
  public:
    explicit StableNeoHookean(const ElasticConstants &constants);

    std::string
    name() const override
    {
      return "stable_neo_hookean";
    }
    bool
    defined_for_inverted() const override
    {
      return true;
    }
    double
    energy_density(const Tensor<2, dim> &F) const override;
    Tensor<2, dim>
    first_piola_stress(const Tensor<2, dim> &F) const override;
    Tensor<4, dim>
    tangent(const Tensor<2, dim> &F) const override;
    void
    stress_and_tangent(const Tensor<2, dim> &F,
                       Tensor<2, dim>       &P,
                       Tensor<4, dim>       &A) const override;
    bool
    has_analytic_projected_tangent() const override
    {
      return true;
    }
    Tensor<4, dim>
    projected_tangent(const Tensor<2, dim> &F) const override;

    /** The reparametrised Lamé parameters mu', lambda' and alpha. */
    double
    model_mu() const
    {
      return mu;
    }
    double
    model_lambda() const
    {
      return lambda;
    }
    double
    model_alpha() const
    {
      return alpha;
    }

  private:
    /** Eigensystem of the exact tangent in the signed-SVD frame of F. */
    material_tools::SingularValueEigensystem<dim>
    eigensystem(const material_tools::SignedSVD<dim> &svd) const;

    double mu;
    double lambda;
    double alpha;
    double psi_0;
  };
} // namespace vbe
