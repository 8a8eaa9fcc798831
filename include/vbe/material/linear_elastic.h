#pragma once

#include <vbe/material/material.h>

namespace vbe
{
  /**
   * @brief Small-strain linear elasticity,
   * psi = mu eps:eps + lambda/2 tr(eps)^2, eps = sym(F - I).
   *
   * A quadratic in F: defined for every F, including det F <= 0, with the
   * constant tangent A_{iJkL} = mu (d_ik d_JL + d_iL d_Jk) + lambda d_iJ d_kL.
   * Only invariant under infinitesimal rotations (psi(Q) > 0 for a finite
   * rotation Q). Plane strain in 2D: eps_{i3} = 0, the same formula.
   */
  template <int dim>
  class LinearElastic : public Material<dim>
  {
  public:
    explicit LinearElastic(const ElasticConstants &constants);

    std::string
    name() const override
    {
      return "linear";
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
    has_compact_tangent() const override
    {
      return true;
    }
    CompactTangent<dim>
    compact_tangent(const Tensor<2, dim> &F) const override;

  private:
    double         mu;
    double         lambda;
    Tensor<4, dim> constant_tangent;
  };
} // namespace vbe
