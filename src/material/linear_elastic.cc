#include <vbe/material/linear_elastic.h>

namespace vbe
{
  namespace
  {
    template <int dim>
    Tensor<2, dim>
    small_strain(const Tensor<2, dim> &F)
    {
      Tensor<2, dim> eps;
      for (unsigned int i = 0; i < dim; ++i)
        for (unsigned int j = 0; j < dim; ++j)
          eps[i][j] = 0.5 * (F[i][j] + F[j][i]) - (i == j ? 1.0 : 0.0);
      return eps;
    }
  } // namespace

  template <int dim>
  LinearElastic<dim>::LinearElastic(const ElasticConstants &constants)
    : mu(constants.lame_mu())
    , lambda(constants.lame_lambda())
  {
    for (unsigned int i = 0; i < dim; ++i)
      for (unsigned int J = 0; J < dim; ++J)
        for (unsigned int k = 0; k < dim; ++k)
          for (unsigned int L = 0; L < dim; ++L)
            constant_tangent[i][J][k][L] =
              mu * ((i == k && J == L ? 1.0 : 0.0) +
                    (i == L && J == k ? 1.0 : 0.0)) +
              lambda * (i == J && k == L ? 1.0 : 0.0);
  }

  template <int dim>
  double
  LinearElastic<dim>::energy_density(const Tensor<2, dim> &F) const
  {
    const Tensor<2, dim> eps = small_strain(F);
    const double         tr  = trace(eps);
    return mu * scalar_product(eps, eps) + 0.5 * lambda * tr * tr;
  }

  template <int dim>
  Tensor<2, dim>
  LinearElastic<dim>::first_piola_stress(const Tensor<2, dim> &F) const
  {
    const Tensor<2, dim> eps = small_strain(F);
    Tensor<2, dim>       P   = 2.0 * mu * eps;
    const double         tr  = trace(eps);
    for (unsigned int i = 0; i < dim; ++i)
      P[i][i] += lambda * tr;
    return P;
  }

  template <int dim>
  Tensor<4, dim>
  LinearElastic<dim>::tangent(const Tensor<2, dim> &) const
  {
    return constant_tangent;
  }

  template <int dim>
  void
  LinearElastic<dim>::stress_and_tangent(const Tensor<2, dim> &F,
                                         Tensor<2, dim>       &P,
                                         Tensor<4, dim>       &A) const
  {
    P = first_piola_stress(F);
    A = constant_tangent;
  }

  template <int dim>
  CompactTangent<dim>
  LinearElastic<dim>::compact_tangent(const Tensor<2, dim> &) const
  {
    CompactTangent<dim> t;
    t.a = mu;
    t.b = mu;
    t.c = lambda;
    for (unsigned int i = 0; i < dim; ++i)
      t.G[i][i] = 1.0;
    return t;
  }

  template class LinearElastic<2>;
  template class LinearElastic<3>;
} // namespace vbe
