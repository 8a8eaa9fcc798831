#include <vbe/material/st_venant_kirchhoff.h>

namespace vbe
{
  namespace
  {
    template <int dim>
    Tensor<2, dim>
    green_lagrange_strain(const Tensor<2, dim> &F)
    {
      Tensor<2, dim> E = 0.5 * (transpose(F) * F);
      for (unsigned int i = 0; i < dim; ++i)
        E[i][i] -= 0.5;
      return E;
    }
  } // namespace

  template <int dim>
  StVenantKirchhoff<dim>::StVenantKirchhoff(const ElasticConstants &constants)
    : mu(constants.lame_mu())
    , lambda(constants.lame_lambda())
  {}

  template <int dim>
  double
  StVenantKirchhoff<dim>::energy_density(const Tensor<2, dim> &F) const
  {
    const Tensor<2, dim> E  = green_lagrange_strain(F);
    const double         tr = trace(E);
    return mu * scalar_product(E, E) + 0.5 * lambda * tr * tr;
  }

  template <int dim>
  Tensor<2, dim>
  StVenantKirchhoff<dim>::second_piola_stress(const Tensor<2, dim> &F) const
  {
    const Tensor<2, dim> E  = green_lagrange_strain(F);
    Tensor<2, dim>       S  = 2.0 * mu * E;
    const double         tr = trace(E);
    for (unsigned int i = 0; i < dim; ++i)
      S[i][i] += lambda * tr;
    return S;
  }

  template <int dim>
  Tensor<2, dim>
  StVenantKirchhoff<dim>::first_piola_stress(const Tensor<2, dim> &F) const
  {
    return F * second_piola_stress(F);
  }

  template <int dim>
  Tensor<4, dim>
  StVenantKirchhoff<dim>::tangent(const Tensor<2, dim> &F) const
  {
    Tensor<2, dim> P;
    Tensor<4, dim> A;
    stress_and_tangent(F, P, A);
    return A;
  }

  template <int dim>
  void
  StVenantKirchhoff<dim>::stress_and_tangent(const Tensor<2, dim> &F,
                                             Tensor<2, dim>       &P,
                                             Tensor<4, dim>       &A) const
  {
    const Tensor<2, dim> S   = second_piola_stress(F);
    const Tensor<2, dim> FFt = F * transpose(F);
    P                        = F * S;
    // P_iJ = F_iM S_MJ, dS_MJ/dF_kL = mu (d_ML F_kJ + F_kM d_JL)
    // + lambda d_MJ F_kL, hence
    // A_iJkL = d_ik S_JL + mu (F_iL F_kJ + (F F^T)_ik d_JL) + lambda F_iJ F_kL.
    for (unsigned int i = 0; i < dim; ++i)
      for (unsigned int J = 0; J < dim; ++J)
        for (unsigned int k = 0; k < dim; ++k)
          for (unsigned int L = 0; L < dim; ++L)
            A[i][J][k][L] = (i == k ? S[J][L] : 0.0) +
                            mu * (F[i][L] * F[k][J] +
                                  (J == L ? FFt[i][k] : 0.0)) +
                            lambda * F[i][J] * F[k][L];
  }

  template class StVenantKirchhoff<2>;
  template class StVenantKirchhoff<3>;
} // namespace vbe
