#pragma once

#include <deal.II/base/tensor.h>

#include <memory>
#include <string>

namespace vbe
{
  using dealii::Tensor;

  /**
   * @brief Elastic constants of one material id, as a user writes them.
   *
   * Every model takes Young's modulus and Poisson's ratio and converts them
   * to Lamé parameters in exactly one place (lame_mu(), lame_lambda()).
   */
  struct ElasticConstants
  {
    double youngs_modulus = 1e6;
    double poissons_ratio = 0.3;
    double density        = 1e3;

    /** Shear modulus mu = E / (2 (1 + nu)). */
    double
    lame_mu() const;
    /** First Lamé parameter lambda = E nu / ((1 + nu)(1 - 2 nu)). */
    double
    lame_lambda() const;
  };

  /**
   * @brief A tangent given by one 2-tensor G and three scalars,
   *
   *   A_{iJkL} = a d_ik d_JL + b G_iL G_kJ + c G_iJ G_kL,
   *
   * what the matrix-free Hessian keeps per quadrature point where the model
   * has one (12 numbers in 3D instead of the 45 of the symmetric
   * dim^2 x dim^2 matrix): Neo-Hookean (G = F^-T), linear elasticity
   * (G = I). The product is A : H = a H + b G H^T G + c (G : H) G.
   */
  template <int dim>
  struct CompactTangent
  {
    double         a = 0.0;
    double         b = 0.0;
    double         c = 0.0;
    Tensor<2, dim> G;

    /** The tangent as a 4th-order tensor. */
    Tensor<4, dim>
    expand() const;
  };

  /**
   * @brief A hyperelastic energy density psi(F) with its derivatives.
   *
   * In 2D every model is the plane-strain restriction of the 3D model
   * (F_33 = 1), so 2D and 3D share one formula.
   */
  template <int dim>
  class Material
  {
  public:
    virtual ~Material() = default;

    /** Registered name, e.g. "neo_hookean". */
    virtual std::string
    name() const = 0;

    /** Whether psi is defined (finite and smooth) for det F <= 0. */
    virtual bool
    defined_for_inverted() const = 0;

    /** Energy density psi(F) per unit reference volume. */
    virtual double
    energy_density(const Tensor<2, dim> &F) const = 0;

    /** First Piola-Kirchhoff stress P = d psi / dF. */
    virtual Tensor<2, dim>
    first_piola_stress(const Tensor<2, dim> &F) const = 0;

    /** Tangent A = dP/dF, A_{iJkL} = d^2 psi / dF_{iJ} dF_{kL}. */
    virtual Tensor<4, dim>
    tangent(const Tensor<2, dim> &F) const = 0;

    /**
     * Stress and tangent in one call (the hot path of assembly); the default
     * calls first_piola_stress() and tangent(), models override to share
     * work.
     */
    virtual void
    stress_and_tangent(const Tensor<2, dim> &F,
                       Tensor<2, dim>       &P,
                       Tensor<4, dim>       &A) const;

    /** Whether projected_tangent() has an analytic eigensystem. */
    virtual bool
    has_analytic_projected_tangent() const
    {
      return false;
    }

    /**
     * The tangent with negative eigenvalues clamped to zero, from an
     * analytic eigensystem. Only called if has_analytic_projected_tangent().
     */
    virtual Tensor<4, dim>
    projected_tangent(const Tensor<2, dim> &F) const;

    /** Whether tangent() has the form of CompactTangent at every F. */
    virtual bool
    has_compact_tangent() const
    {
      return false;
    }

    /** tangent(F) as a CompactTangent. Only called if
     * has_compact_tangent(). */
    virtual CompactTangent<dim>
    compact_tangent(const Tensor<2, dim> &F) const;
  };

} // namespace vbe
