#include <vbe/material/neo_hookean.h>

#include <cmath>
#include <limits>

namespace vbe
{
  template <int dim>
  NeoHookean<dim>::NeoHookean(const ElasticConstants &constants)
    : mu(constants.lame_mu())
    , lambda(constants.lame_lambda())
  {}

  template <int dim>
  double
  NeoHookean<dim>::energy_density(const Tensor<2, dim> &F) const
  {
    const double J = determinant(F);
    if (!(J > 0.0))
      return std::numeric_limits<double>::infinity();
    const double log_J = std::log(J);
    // tr(C) - dim equals I_C - 3 in plane strain as well (F_33 = 1).
    return 0.5 * mu * (scalar_product(F, F) - dim) - mu * log_J +
           0.5 * lambda * log_J * log_J;
  }

  template <int dim>
  Tensor<2, dim>
  NeoHookean<dim>::first_piola_stress(const Tensor<2, dim> &F) const
  {
    const double         J     = determinant(F);
    const Tensor<2, dim> F_invT = transpose(invert(F));
    return mu * F + (lambda * std::log(J) - mu) * F_invT;
  }

  template <int dim>
  Tensor<4, dim>
  NeoHookean<dim>::tangent(const Tensor<2, dim> &F) const
  {
    Tensor<2, dim> P;
    Tensor<4, dim> A;
    stress_and_tangent(F, P, A);
    return A;
  }

  template <int dim>
  void
  NeoHookean<dim>::stress_and_tangent(const Tensor<2, dim> &F,
                                      Tensor<2, dim>       &P,
                                      Tensor<4, dim>       &A) const
  {
    const double         J      = determinant(F);
    const Tensor<2, dim> F_inv  = invert(F);
    const double         log_J  = std::log(J);
    const double         c      = lambda * log_J - mu;
    P = mu * F + c * transpose(F_inv);
    // d(F^-T)_{iJ}/dF_{kL} = -F^-1_{Jk} F^-1_{Li}
    for (unsigned int i = 0; i < dim; ++i)
      for (unsigned int J_ = 0; J_ < dim; ++J_)
        for (unsigned int k = 0; k < dim; ++k)
          for (unsigned int L = 0; L < dim; ++L)
            A[i][J_][k][L] = (i == k && J_ == L ? mu : 0.0) +
                             lambda * F_inv[J_][i] * F_inv[L][k] -
                             c * F_inv[J_][k] * F_inv[L][i];
  }

  template <int dim>
  CompactTangent<dim>
  NeoHookean<dim>::compact_tangent(const Tensor<2, dim> &F) const
  {
    // A : H = mu H + (mu - lambda ln J) F^-T H^T F^-T + lambda (F^-T : H) F^-T
    CompactTangent<dim> t;
    t.a = mu;
    t.b = mu - lambda * std::log(determinant(F));
    t.c = lambda;
    t.G = transpose(invert(F));
    return t;
  }

  template class NeoHookean<2>;
  template class NeoHookean<3>;
} // namespace vbe
