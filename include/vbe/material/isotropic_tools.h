#pragma once

#include <deal.II/base/tensor.h>

#include <array>

/**
 * @file
 * Shared kinematic helpers for the isotropic material models: the cofactor
 * of F and its derivative, the inversion-safe ("signed") SVD, and the
 * assembly of a tangent from its singular-value eigensystem.
 *
 * Index convention for fourth-order tensors: A[i][J][k][L] =
 * d^2 psi / dF_{iJ} dF_{kL}.
 */
namespace vbe
{
  namespace material_tools
  {
    using dealii::Tensor;

    /** Number of unordered pairs (i < j) of singular values: 1 in 2D, 3 in 3D. */
    template <int dim>
    constexpr unsigned int n_pairs = dim * (dim - 1) / 2;

    /**
     * The pairs (i, j) with i < j and, in 3D, the remaining index k:
     * 3D: (0,1;2), (0,2;1), (1,2;0); 2D: (0,1;-) with k = dim (no third
     * in-plane singular value; plane strain has sigma_3 = 1).
     */
    struct PairIndices
    {
      unsigned int i, j, k;
    };
    template <int dim>
    PairIndices
    pair(const unsigned int p);

    /** prod_{m != a} sigma_m = d(sigma_1 ... sigma_dim) / d sigma_a. */
    template <int dim>
    double
    product_except(const Tensor<1, dim> &sigma, const unsigned int a)
    {
      double p = 1.0;
      for (unsigned int m = 0; m < dim; ++m)
        if (m != a)
          p *= sigma[m];
      return p;
    }

    /**
     * prod_{m != a, b} sigma_m for a != b: sigma_k in 3D, 1 in 2D (the
     * plane-strain sigma_3 = 1).
     */
    template <int dim>
    double
    product_except(const Tensor<1, dim> &sigma,
                   const unsigned int    a,
                   const unsigned int    b)
    {
      double p = 1.0;
      for (unsigned int m = 0; m < dim; ++m)
        if (m != a && m != b)
          p *= sigma[m];
      return p;
    }

    /** cof(F) = d det F / dF (= J F^{-T} for invertible F, defined for any F). */
    template <int dim>
    Tensor<2, dim>
    cofactor(const Tensor<2, dim> &F);

    /**
     * A += factor * d^2 det F / dF dF:
     * 3D: eps_{ikm} eps_{JLN} F_{mN}; 2D: eps_{ik} eps_{JL}.
     */
    template <int dim>
    void
    add_determinant_hessian(const Tensor<2, dim> &F,
                            const double          factor,
                            Tensor<4, dim>       &A);

    /** A += factor * (X (x) Y), i.e. A_{iJkL} += factor X_{iJ} Y_{kL}. */
    template <int dim>
    void
    add_outer(const Tensor<2, dim> &X,
              const Tensor<2, dim> &Y,
              const double          factor,
              Tensor<4, dim>       &A);

    /**
     * @brief F = U diag(sigma) V^T with det U = det V = +1 (rotations).
     *
     * The inversion-safe convention of Irving, Teran, Fedkiw (2004) and
     * McAdams et al. (2011): singular values are sorted decreasingly and only
     * the smallest one may be negative (sign(sigma_min) = sign(det F)).
     * Then R = U V^T is the rotation closest to F, also for det F < 0.
     * In 2D this is the plane-strain restriction with R_33 = 1.
     */
    template <int dim>
    struct SignedSVD
    {
      Tensor<2, dim> U;
      Tensor<2, dim> V;
      Tensor<1, dim> sigma;

      /** U diag(d) V^T. */
      Tensor<2, dim>
      rotate(const Tensor<1, dim> &d) const;
      /** U X V^T. */
      Tensor<2, dim>
      rotate(const Tensor<2, dim> &X) const;
      /** R = U V^T. */
      Tensor<2, dim>
      rotation() const;
    };

    /** Signed SVD of F (Eigen::JacobiSVD, then sign fix). */
    template <int dim>
    SignedSVD<dim>
    signed_svd(const Tensor<2, dim> &F);

    /**
     * U (e_i e_j^T - e_j e_i^T) V^T / sqrt(2): the unit "twist" matrix of
     * pair (i, j) (Kim & Eberle, "Dynamic Deformables", 2022).
     */
    template <int dim>
    Tensor<2, dim>
    twist_matrix(const SignedSVD<dim> &svd,
                 const unsigned int    i,
                 const unsigned int    j);

    /** U (e_i e_j^T + e_j e_i^T) V^T / sqrt(2): the unit "flip" matrix. */
    template <int dim>
    Tensor<2, dim>
    flip_matrix(const SignedSVD<dim> &svd,
                const unsigned int    i,
                const unsigned int    j);

    /**
     * @brief The eigensystem of the tangent of an isotropic energy
     * psi(sigma_1, .., sigma_dim) in terms of its signed singular values
     * (Smith, de Goes, Kim 2019, "Analytic Eigensystems for Isotropic
     * Distortion Energies"):
     *  - scaling block: the dim x dim matrix d^2 psi / d sigma_a d sigma_b,
     *    acting on the subspace spanned by U e_a e_a^T V^T;
     *  - for each pair p = (i, j): the twist eigenvalue
     *    (psi_i + psi_j) / (sigma_i + sigma_j) and the flip eigenvalue
     *    (psi_i - psi_j) / (sigma_i - sigma_j), each model giving them in a
     *    division-free closed form where possible.
     */
    template <int dim>
    struct SingularValueEigensystem
    {
      Tensor<2, dim>                      scaling_hessian;
      std::array<double, n_pairs<dim>> twist;
      std::array<double, n_pairs<dim>> flip;
    };

    /**
     * Sum of lambda_m Q_m (x) Q_m over the dim^2 eigenpairs. With
     * @p clamp_negative, every negative eigenvalue is replaced by 0 (the
     * scaling block is diagonalised with Eigen::SelfAdjointEigenSolver);
     * the result is then the closest PSD tensor in the Frobenius norm.
     */
    template <int dim>
    Tensor<4, dim>
    tangent_from_eigensystem(const SignedSVD<dim>                &svd,
                             const SingularValueEigensystem<dim> &eig,
                             const bool clamp_negative);
  } // namespace material_tools
} // namespace vbe
