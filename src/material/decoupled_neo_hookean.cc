#include <vbe/material/decoupled_neo_hookean.h>

#include <cmath>
#include <limits>

namespace vbe
{
  namespace
  {
    /** I_C of the 3D deformation (F_33 = 1 in plane strain). */
    template <int dim>
    double
    first_invariant(const Tensor<2, dim> &F)
    {
      return scalar_product(F, F) + (3 - dim);
    }
  } // namespace

  template <int dim>
  DecoupledNeoHookean<dim>::DecoupledNeoHookean(const ElasticConstants &constants)
    : mu(constants.lame_mu())
    , kappa(constants.lame_lambda() + 2.0 / 3.0 * constants.lame_mu())
  {}

  template <int dim>
  double
  DecoupledNeoHookean<dim>::energy_density(const Tensor<2, dim> &F) const
  {
    const double J = determinant(F);
    if (!(J > 0.0))
      return std::numeric_limits<double>::infinity();
    return 0.5 * mu * (std::pow(J, -2.0 / 3.0) * first_invariant(F) - 3.0) +
           0.25 * kappa * (J * J - 1.0 - 2.0 * std::log(J));
  }

  template <int dim>
  Tensor<2, dim>
  DecoupledNeoHookean<dim>::first_piola_stress(const Tensor<2, dim> &F) const
  {
    // P = mu J^(-2/3) (F - I_C/3 F^-T) + kappa/2 (J^2 - 1) F^-T
    const double         J      = determinant(F);
    const double         a      = mu * std::pow(J, -2.0 / 3.0);
    const Tensor<2, dim> F_invT = transpose(invert(F));
    return a * F +
           (0.5 * kappa * (J * J - 1.0) - a * first_invariant(F) / 3.0) * F_invT;
  }

  template <int dim>
  Tensor<4, dim>
  DecoupledNeoHookean<dim>::tangent(const Tensor<2, dim> &F) const
  {
    Tensor<2, dim> P;
    Tensor<4, dim> A;
    stress_and_tangent(F, P, A);
    return A;
  }

  template <int dim>
  void
  DecoupledNeoHookean<dim>::stress_and_tangent(const Tensor<2, dim> &F,
                                               Tensor<2, dim>       &P,
                                               Tensor<4, dim>       &A) const
  {
    const double         J     = determinant(F);
    const double         a     = mu * std::pow(J, -2.0 / 3.0);
    const double         I     = first_invariant(F);
    const double         b     = 0.5 * kappa * (J * J - 1.0);
    const Tensor<2, dim> F_inv = invert(F);
    P = a * F + (b - a * I / 3.0) * transpose(F_inv);
    // With da/dF = -2/3 a F^-T, dI/dF = 2 F, dJ/dF = J F^-T and
    // d(F^-T)_{iJ}/dF_{kL} = -F^-1_{Jk} F^-1_{Li}:
    const double c_FF  = 2.0 / 9.0 * a * I + kappa * J * J; // F^-T (x) F^-T
    const double c_rot = a * I / 3.0 - b;                    // F^-1_Jk F^-1_Li
    for (unsigned int i = 0; i < dim; ++i)
      for (unsigned int J_ = 0; J_ < dim; ++J_)
        for (unsigned int k = 0; k < dim; ++k)
          for (unsigned int L = 0; L < dim; ++L)
            A[i][J_][k][L] =
              (i == k && J_ == L ? a : 0.0) -
              2.0 / 3.0 * a * (F[i][J_] * F_inv[L][k] + F_inv[J_][i] * F[k][L]) +
              c_FF * F_inv[J_][i] * F_inv[L][k] + c_rot * F_inv[J_][k] * F_inv[L][i];
  }

  template class DecoupledNeoHookean<2>;
  template class DecoupledNeoHookean<3>;
} // namespace vbe
