#pragma once

#include <vbe/material/material.h>

namespace vbe
{
  /**
   * @brief St. Venant-Kirchhoff,
   * psi = mu E:E + lambda/2 tr(E)^2, E = (F^T F - I) / 2.
   *
   * Linear elasticity written in the Green-Lagrange strain (e.g. Bonet &
   * Wood, "Nonlinear Continuum Mechanics for FE Analysis"). A polynomial in
   * F: defined for det F <= 0, but it does not resist inversion (psi is
   * finite, even zero, for reflections) and softens under strong
   * compression. P = F S with S = 2 mu E + lambda tr(E) I.
   * Plane strain in 2D: E_{i3} = 0, the same formula.
   */
  template <int dim>
  class StVenantKirchhoff : public Material<dim>
  {
  public:
    explicit StVenantKirchhoff(const ElasticConstants &constants);

    std::string
    name() const override
    {
      return "stvk";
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

  private:
    /** Second Piola-Kirchhoff stress S(E). */
    Tensor<2, dim>
    second_piola_stress(const Tensor<2, dim> &F) const;

    double mu;
    double lambda;
  };
} // namespace vbe
