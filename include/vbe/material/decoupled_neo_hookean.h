#pragma once

#include <vbe/material/material.h>

namespace vbe
{
  /**
   * @brief Neo-Hookean with an isochoric-volumetric split,
   * psi = mu/2 (J^(-2/3) I_C - 3) + kappa/4 (J^2 - 1 - 2 ln J),
   * kappa = lambda + 2/3 mu (the bulk modulus).
   *
   * The compressible form of deal.II's step-44 volumetric part and of the
   * code gallery's quasi-static finite-strain example, so that results can
   * be compared with theirs. Undefined for J <= 0. Plane strain in 2D:
   * I_C = tr(C) + 1 and the exponent stays -2/3 (the 3D model at F_33 = 1).
   */
  template <int dim>
  class DecoupledNeoHookean : public Material<dim>
  {
  public:
    explicit DecoupledNeoHookean(const ElasticConstants &constants);

    std::string
    name() const override
    {
      return "decoupled_neo_hookean";
    }
    bool
    defined_for_inverted() const override
    {
      return false;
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

  private:
    double mu;
    double kappa;
  };
} // namespace vbe
