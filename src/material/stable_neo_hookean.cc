#include <vbe/material/stable_neo_hookean.h>

#include <cmath>

namespace vbe
{
  namespace
  {
    // I_C = tr(F^T F) in 3D; plane strain adds F_33^2 = 1 in 2D.
    template <int dim>
    double
    first_invariant(const Tensor<2, dim> &F)
    {
      return scalar_product(F, F) + (dim == 2 ? 1.0 : 0.0);
    }
  } // namespace

  template <int dim>
  StableNeoHookean<dim>::StableNeoHookean(const ElasticConstants &constants)
    : mu(4.0 / 3.0 * constants.lame_mu())
    , lambda(constants.lame_lambda() + 5.0 / 6.0 * constants.lame_mu())
    , alpha(1.0 + mu / lambda - mu / (4.0 * lambda))
    , psi_0(0.5 * lambda * (1.0 - alpha) * (1.0 - alpha) -
            0.5 * mu * std::log(4.0))
  {}

  template <int dim>
  double
  StableNeoHookean<dim>::energy_density(const Tensor<2, dim> &F) const
  {
    const double I_C = first_invariant(F);
    const double J   = determinant(F);
    return 0.5 * mu * (I_C - 3.0) + 0.5 * lambda * (J - alpha) * (J - alpha) -
           0.5 * mu * std::log(I_C + 1.0) - psi_0;
  }

  template <int dim>
  Tensor<2, dim>
  StableNeoHookean<dim>::first_piola_stress(const Tensor<2, dim> &F) const
  {
    const double I_C = first_invariant(F);
    const double J   = determinant(F);
    return mu * (1.0 - 1.0 / (I_C + 1.0)) * F +
           lambda * (J - alpha) * material_tools::cofactor(F);
  }

  template <int dim>
  Tensor<4, dim>
  StableNeoHookean<dim>::tangent(const Tensor<2, dim> &F) const
  {
    Tensor<2, dim> P;
    Tensor<4, dim> A;
    stress_and_tangent(F, P, A);
    return A;
  }

  template <int dim>
  void
  StableNeoHookean<dim>::stress_and_tangent(const Tensor<2, dim> &F,
                                            Tensor<2, dim>       &P,
                                            Tensor<4, dim>       &A) const
  {
    const double         I_C   = first_invariant(F);
    const double         J     = determinant(F);
    const Tensor<2, dim> cof   = material_tools::cofactor(F);
    const double         shear = mu * (1.0 - 1.0 / (I_C + 1.0));
    const double         vol   = lambda * (J - alpha);
    P                          = shear * F + vol * cof;
    // A = shear Id + 2 mu / (I_C + 1)^2 F (x) F + lambda cof (x) cof
    //     + lambda (J - alpha) d^2 J / dF^2
    A = Tensor<4, dim>();
    for (unsigned int i = 0; i < dim; ++i)
      for (unsigned int J_ = 0; J_ < dim; ++J_)
        A[i][J_][i][J_] = shear;
    material_tools::add_outer(F, F, 2.0 * mu / ((I_C + 1.0) * (I_C + 1.0)), A);
    material_tools::add_outer(cof, cof, lambda, A);
    material_tools::add_determinant_hessian(F, vol, A);
  }

  template <int dim>
  material_tools::SingularValueEigensystem<dim>
  StableNeoHookean<dim>::eigensystem(
    const material_tools::SignedSVD<dim> &svd) const
  {
    // psi = f(I_C) + g(J) with psi_a = d psi / d sigma_a
    //     = 2 f' sigma_a + g' prod_{m != a} sigma_m.
    const Tensor<1, dim> &s   = svd.sigma;
    double                I_C = (dim == 2 ? 1.0 : 0.0);
    double                J   = 1.0;
    for (unsigned int a = 0; a < dim; ++a)
      {
        I_C += s[a] * s[a];
        J *= s[a];
      }
    const double f1 = 0.5 * mu * (1.0 - 1.0 / (I_C + 1.0)); // f'
    const double f2 = 0.5 * mu / ((I_C + 1.0) * (I_C + 1.0)); // f''
    const double g1 = lambda * (J - alpha);                   // g'
    const double g2 = lambda;                                 // g''

    using material_tools::product_except;
    material_tools::SingularValueEigensystem<dim> eig;
    for (unsigned int a = 0; a < dim; ++a)
      for (unsigned int b = 0; b < dim; ++b)
        eig.scaling_hessian[a][b] = 4.0 * f2 * s[a] * s[b] +
                                    g2 * product_except(s, a) * product_except(s, b) +
                                    (a == b ? 2.0 * f1 : g1 * product_except(s, a, b));
    for (unsigned int p = 0; p < material_tools::n_pairs<dim>; ++p)
      {
        const auto ij = material_tools::pair<dim>(p);
        // (psi_i + psi_j) / (sigma_i + sigma_j) and
        // (psi_i - psi_j) / (sigma_i - sigma_j), division-free.
        eig.twist[p] = 2.0 * f1 + g1 * product_except(s, ij.i, ij.j);
        eig.flip[p]  = 2.0 * f1 - g1 * product_except(s, ij.i, ij.j);
      }
    return eig;
  }

  template <int dim>
  Tensor<4, dim>
  StableNeoHookean<dim>::projected_tangent(const Tensor<2, dim> &F) const
  {
    const auto svd = material_tools::signed_svd(F);
    return material_tools::tangent_from_eigensystem(svd, eigensystem(svd), true);
  }

  template class StableNeoHookean<2>;
  template class StableNeoHookean<3>;
} // namespace vbe
