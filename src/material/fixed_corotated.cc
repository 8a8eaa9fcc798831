#include <vbe/material/fixed_corotated.h>

#include <algorithm>

namespace vbe
{
  namespace
  {
    // sigma_i + sigma_j >= 0 with the signed SVD; it vanishes only on the
    // measure-zero set where the rotation (and the tangent) is singular.
    // The floor keeps the result finite there.
    constexpr double min_pair_sum = 1e-12;
  } // namespace

  template <int dim>
  FixedCorotated<dim>::FixedCorotated(const ElasticConstants &constants)
    : mu(constants.lame_mu())
    , lambda(constants.lame_lambda())
  {}

  template <int dim>
  double
  FixedCorotated<dim>::energy_density(const Tensor<2, dim> &F) const
  {
    const auto   svd = material_tools::signed_svd(F);
    const double J   = determinant(F);
    double       dev = 0.0;
    for (unsigned int a = 0; a < dim; ++a)
      dev += (svd.sigma[a] - 1.0) * (svd.sigma[a] - 1.0);
    return mu * dev + 0.5 * lambda * (J - 1.0) * (J - 1.0);
  }

  template <int dim>
  Tensor<2, dim>
  FixedCorotated<dim>::stress(const Tensor<2, dim>                 &F,
                              const material_tools::SignedSVD<dim> &svd) const
  {
    const double J = determinant(F);
    return 2.0 * mu * (F - svd.rotation()) +
           lambda * (J - 1.0) * material_tools::cofactor(F);
  }

  template <int dim>
  Tensor<2, dim>
  FixedCorotated<dim>::first_piola_stress(const Tensor<2, dim> &F) const
  {
    return stress(F, material_tools::signed_svd(F));
  }

  template <int dim>
  Tensor<4, dim>
  FixedCorotated<dim>::tangent(const Tensor<2, dim> &F) const
  {
    Tensor<2, dim> P;
    Tensor<4, dim> A;
    stress_and_tangent(F, P, A);
    return A;
  }

  template <int dim>
  void
  FixedCorotated<dim>::stress_and_tangent(const Tensor<2, dim> &F,
                                          Tensor<2, dim>       &P,
                                          Tensor<4, dim>       &A) const
  {
    const auto           svd = material_tools::signed_svd(F);
    const double         J   = determinant(F);
    const Tensor<2, dim> cof = material_tools::cofactor(F);
    P = 2.0 * mu * (F - svd.rotation()) + lambda * (J - 1.0) * cof;

    A = Tensor<4, dim>();
    for (unsigned int i = 0; i < dim; ++i)
      for (unsigned int J_ = 0; J_ < dim; ++J_)
        A[i][J_][i][J_] = 2.0 * mu;
    // - 2 mu dR/dF, dR/dF = sum_pairs 2 / (sigma_i + sigma_j) T (x) T.
    for (unsigned int p = 0; p < material_tools::n_pairs<dim>; ++p)
      {
        const auto           ij = material_tools::pair<dim>(p);
        const Tensor<2, dim> T  = material_tools::twist_matrix(svd, ij.i, ij.j);
        const double         sum =
          std::max(svd.sigma[ij.i] + svd.sigma[ij.j], min_pair_sum);
        material_tools::add_outer(T, T, -4.0 * mu / sum, A);
      }
    material_tools::add_outer(cof, cof, lambda, A);
    material_tools::add_determinant_hessian(F, lambda * (J - 1.0), A);
  }

  template <int dim>
  Tensor<4, dim>
  FixedCorotated<dim>::projected_tangent(const Tensor<2, dim> &F) const
  {
    using material_tools::product_except;
    const auto            svd = material_tools::signed_svd(F);
    const Tensor<1, dim> &s   = svd.sigma;
    double                J   = 1.0;
    for (unsigned int a = 0; a < dim; ++a)
      J *= s[a];
    const double g1 = lambda * (J - 1.0);

    // psi_a = 2 mu (sigma_a - 1) + lambda (J - 1) prod_{m != a} sigma_m.
    material_tools::SingularValueEigensystem<dim> eig;
    for (unsigned int a = 0; a < dim; ++a)
      for (unsigned int b = 0; b < dim; ++b)
        eig.scaling_hessian[a][b] =
          lambda * product_except(s, a) * product_except(s, b) +
          (a == b ? 2.0 * mu : g1 * product_except(s, a, b));
    for (unsigned int p = 0; p < material_tools::n_pairs<dim>; ++p)
      {
        const auto   ij  = material_tools::pair<dim>(p);
        const double sum = std::max(s[ij.i] + s[ij.j], min_pair_sum);
        const double sk  = product_except(s, ij.i, ij.j);
        eig.twist[p]     = 2.0 * mu * (1.0 - 2.0 / sum) + g1 * sk;
        eig.flip[p]      = 2.0 * mu - g1 * sk;
      }
    return material_tools::tangent_from_eigensystem(svd, eig, true);
  }

  template class FixedCorotated<2>;
  template class FixedCorotated<3>;
} // namespace vbe
