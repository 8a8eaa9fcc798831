#include <vbe/material/material.h>

#include <stdexcept>

namespace vbe
{
  double
  ElasticConstants::lame_mu() const
  {
    return youngs_modulus / (2.0 * (1.0 + poissons_ratio));
  }

  double
  ElasticConstants::lame_lambda() const
  {
    return youngs_modulus * poissons_ratio /
           ((1.0 + poissons_ratio) * (1.0 - 2.0 * poissons_ratio));
  }

  template <int dim>
  void
  Material<dim>::stress_and_tangent(const Tensor<2, dim> &F,
                                    Tensor<2, dim>       &P,
                                    Tensor<4, dim>       &A) const
  {
    P = first_piola_stress(F);
    A = tangent(F);
  }

  template <int dim>
  Tensor<4, dim>
  Material<dim>::projected_tangent(const Tensor<2, dim> &) const
  {
    throw std::logic_error("material " + name() +
                           " has no analytic projected tangent");
  }

  template <int dim>
  Tensor<4, dim>
  CompactTangent<dim>::expand() const
  {
    Tensor<4, dim> A;
    for (unsigned int i = 0; i < dim; ++i)
      for (unsigned int J = 0; J < dim; ++J)
        for (unsigned int k = 0; k < dim; ++k)
          for (unsigned int L = 0; L < dim; ++L)
            A[i][J][k][L] = (i == k && J == L ? a : 0.0) +
                            b * G[i][L] * G[k][J] + c * G[i][J] * G[k][L];
    return A;
  }

  template <int dim>
  CompactTangent<dim>
  Material<dim>::compact_tangent(const Tensor<2, dim> &) const
  {
    throw std::logic_error("material " + name() + " has no compact tangent");
  }

  template struct CompactTangent<2>;
  template struct CompactTangent<3>;
  template class Material<2>;
  template class Material<3>;
} // namespace vbe
