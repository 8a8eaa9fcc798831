#pragma once

#include <vbe/material/isotropic_tools.h>
#include <vbe/material/material.h>

namespace vbe
{
  /**
   * @brief Fixed corotated elasticity of Stomakhin, Howes, Schroeder, Teran
   * (2012), "Energetically Consistent Invertible Elasticity", SCA:
   *
   *   psi = mu ||F - R||^2 + lambda/2 (J - 1)^2
   *       = mu sum_a (sigma_a - 1)^2 + lambda/2 (J - 1)^2,
   *
   * with R = U V^T from the signed SVD (det U = det V = 1, only the smallest
   * singular value negative; Irving et al. 2004, McAdams et al. 2011), so it
   * is defined and continuous for inverted F. 2D is plane strain with
   * R_33 = 1. The small-strain limit is `linear` with the same mu, lambda.
   *
   * P = 2 mu (F - R) + lambda (J - 1) cof F.
   * Tangent: A = 2 mu (Id - dR/dF) + lambda cof (x) cof
   *            + lambda (J - 1) d^2 J / dF^2,
   * with the rotation gradient dR/dF = sum_{i<j} 2 / (sigma_i + sigma_j)
   * T_ij (x) T_ij, T_ij = U (e_i e_j^T - e_j e_i^T) V^T / sqrt 2 (Kim &
   * Eberle, "Dynamic Deformables", SIGGRAPH course 2022, Sec. 5). It is
   * singular where sigma_i + sigma_j = 0 (only possible for det F <= 0).
   *
   * Projected tangent from the eigensystem: twist eigenvalues
   * 2 mu (1 - 2 / (sigma_i + sigma_j)) + lambda (J - 1) sigma_k, flip
   * eigenvalues 2 mu - lambda (J - 1) sigma_k (sigma_k = 1 in 2D), and the
   * dim x dim scaling block d^2 psi / d sigma^2, clamped at zero.
   */
  template <int dim>
  class FixedCorotated : public Material<dim>
  {
  public:
    explicit FixedCorotated(const ElasticConstants &constants);

    std::string
    name() const override
    {
      return "fixed_corotated";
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

  private:
    Tensor<2, dim>
    stress(const Tensor<2, dim>                 &F,
           const material_tools::SignedSVD<dim> &svd) const;

    double mu;
    double lambda;
  };
} // namespace vbe
