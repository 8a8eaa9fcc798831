#pragma once

#include <vbe/material/material.h>

namespace vbe
{
  /**
   * @brief Compressible Neo-Hookean,
   * psi = mu/2 (I_C - 3) - mu ln J + lambda/2 (ln J)^2.
   *
   * Undefined for J <= 0 (ln J); the solver must never evaluate it there.
   * Plane strain in 2D: I_C = tr(C) + 1.
   */
  template <int dim>
  class NeoHookean : public Material<dim>
  {
  public:
    explicit NeoHookean(const ElasticConstants &constants);

    std::string
    name() const override
    {
      return "neo_hookean";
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
    bool
    has_compact_tangent() const override
    {
      return true;
    }
    CompactTangent<dim>
    compact_tangent(const Tensor<2, dim> &F) const override;

  private:
    double mu;
    double lambda;
  };
} // namespace vbe
