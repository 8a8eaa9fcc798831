#include <vbe/material/isotropic_tools.h>

#include <Eigen/Dense>

#include <cmath>

namespace vbe
{
  namespace material_tools
  {
    namespace
    {
      // Levi-Civita symbol in 3D.
      constexpr double
      levi_civita(const unsigned int i, const unsigned int j, const unsigned int k)
      {
        return (i == j || j == k || i == k) ?
                 0.0 :
                 (((i + 1) % 3 == j) ? 1.0 : -1.0);
      }
    } // namespace

    template <int dim>
    PairIndices
    pair(const unsigned int p)
    {
      if constexpr (dim == 2)
        {
          (void)p;
          return {0, 1, 2};
        }
      else
        {
          static constexpr PairIndices pairs[3] = {{0, 1, 2}, {0, 2, 1}, {1, 2, 0}};
          return pairs[p];
        }
    }

    template <int dim>
    Tensor<2, dim>
    cofactor(const Tensor<2, dim> &F)
    {
      Tensor<2, dim> C;
      if constexpr (dim == 2)
        {
          C[0][0] = F[1][1];
          C[0][1] = -F[1][0];
          C[1][0] = -F[0][1];
          C[1][1] = F[0][0];
        }
      else
        {
          // Column J of cof(F) is the cross product of the other two columns
          // of F (cyclic), since det F = F_{:,0} . (F_{:,1} x F_{:,2}).
          for (unsigned int J = 0; J < 3; ++J)
            {
              const unsigned int a = (J + 1) % 3, b = (J + 2) % 3;
              for (unsigned int i = 0; i < 3; ++i)
                {
                  const unsigned int m = (i + 1) % 3, n = (i + 2) % 3;
                  C[i][J] = F[m][a] * F[n][b] - F[n][a] * F[m][b];
                }
            }
        }
      return C;
    }

    template <int dim>
    void
    add_determinant_hessian(const Tensor<2, dim> &F,
                            const double          factor,
                            Tensor<4, dim>       &A)
    {
      if constexpr (dim == 2)
        {
          (void)F;
          // eps_{ik} eps_{JL}: nonzero only for i != k and J != L.
          for (unsigned int i = 0; i < 2; ++i)
            for (unsigned int J = 0; J < 2; ++J)
              {
                const unsigned int k = 1 - i, L = 1 - J;
                A[i][J][k][L] += factor * (i == J ? 1.0 : -1.0);
              }
        }
      else
        {
          for (unsigned int i = 0; i < 3; ++i)
            for (unsigned int k = 0; k < 3; ++k)
              {
                if (i == k)
                  continue;
                const unsigned int m   = 3 - i - k;
                const double       eik = levi_civita(i, k, m);
                for (unsigned int J = 0; J < 3; ++J)
                  for (unsigned int L = 0; L < 3; ++L)
                    {
                      if (J == L)
                        continue;
                      const unsigned int N = 3 - J - L;
                      A[i][J][k][L] +=
                        factor * eik * levi_civita(J, L, N) * F[m][N];
                    }
              }
        }
    }

    template <int dim>
    void
    add_outer(const Tensor<2, dim> &X,
              const Tensor<2, dim> &Y,
              const double          factor,
              Tensor<4, dim>       &A)
    {
      for (unsigned int i = 0; i < dim; ++i)
        for (unsigned int J = 0; J < dim; ++J)
          {
            const double x = factor * X[i][J];
            for (unsigned int k = 0; k < dim; ++k)
              for (unsigned int L = 0; L < dim; ++L)
                A[i][J][k][L] += x * Y[k][L];
          }
    }

    template <int dim>
    Tensor<2, dim>
    SignedSVD<dim>::rotate(const Tensor<1, dim> &d) const
    {
      Tensor<2, dim> X;
      for (unsigned int i = 0; i < dim; ++i)
        for (unsigned int J = 0; J < dim; ++J)
          for (unsigned int a = 0; a < dim; ++a)
            X[i][J] += U[i][a] * d[a] * V[J][a];
      return X;
    }

    template <int dim>
    Tensor<2, dim>
    SignedSVD<dim>::rotate(const Tensor<2, dim> &X) const
    {
      return U * X * transpose(V);
    }

    template <int dim>
    Tensor<2, dim>
    SignedSVD<dim>::rotation() const
    {
      return U * transpose(V);
    }

    template <int dim>
    SignedSVD<dim>
    signed_svd(const Tensor<2, dim> &F)
    {
      using Mat = Eigen::Matrix<double, dim, dim>;
      Mat M;
      for (unsigned int i = 0; i < dim; ++i)
        for (unsigned int j = 0; j < dim; ++j)
          M(i, j) = F[i][j];
      // Two-sided Jacobi SVD: accurate to machine precision for small
      // matrices, singular values sorted decreasingly.
      const Eigen::JacobiSVD<Mat> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
      Mat                       U     = svd.matrixU();
      Mat                       V     = svd.matrixV();
      Eigen::Matrix<double, dim, 1> sigma = svd.singularValues();
      // Make U and V rotations by flipping the column of the smallest
      // singular value; each flip negates that singular value, so it ends up
      // negative exactly when det F < 0.
      if (U.determinant() < 0.0)
        {
          U.col(dim - 1) *= -1.0;
          sigma(dim - 1) *= -1.0;
        }
      if (V.determinant() < 0.0)
        {
          V.col(dim - 1) *= -1.0;
          sigma(dim - 1) *= -1.0;
        }
      SignedSVD<dim> result;
      for (unsigned int i = 0; i < dim; ++i)
        {
          result.sigma[i] = sigma(i);
          for (unsigned int j = 0; j < dim; ++j)
            {
              result.U[i][j] = U(i, j);
              result.V[i][j] = V(i, j);
            }
        }
      return result;
    }

    template <int dim>
    Tensor<2, dim>
    twist_matrix(const SignedSVD<dim> &svd,
                 const unsigned int    i,
                 const unsigned int    j)
    {
      Tensor<2, dim> X;
      X[i][j] = 1.0 / std::sqrt(2.0);
      X[j][i] = -1.0 / std::sqrt(2.0);
      return svd.rotate(X);
    }

    template <int dim>
    Tensor<2, dim>
    flip_matrix(const SignedSVD<dim> &svd,
                const unsigned int    i,
                const unsigned int    j)
    {
      Tensor<2, dim> X;
      X[i][j] = 1.0 / std::sqrt(2.0);
      X[j][i] = 1.0 / std::sqrt(2.0);
      return svd.rotate(X);
    }

    template <int dim>
    Tensor<4, dim>
    tangent_from_eigensystem(const SignedSVD<dim>                &svd,
                             const SingularValueEigensystem<dim> &eig,
                             const bool clamp_negative)
    {
      Tensor<4, dim> A;
      const auto clamp = [clamp_negative](const double value) {
        return (clamp_negative && value < 0.0) ? 0.0 : value;
      };

      // Scaling block.
      if (clamp_negative)
        {
          using Mat = Eigen::Matrix<double, dim, dim>;
          Mat S;
          for (unsigned int a = 0; a < dim; ++a)
            for (unsigned int b = 0; b < dim; ++b)
              S(a, b) = 0.5 * (eig.scaling_hessian[a][b] + eig.scaling_hessian[b][a]);
          const Eigen::SelfAdjointEigenSolver<Mat> solver(S);
          for (unsigned int m = 0; m < dim; ++m)
            {
              const double value = clamp(solver.eigenvalues()(m));
              if (value == 0.0)
                continue;
              Tensor<1, dim> z;
              for (unsigned int a = 0; a < dim; ++a)
                z[a] = solver.eigenvectors()(a, m);
              const Tensor<2, dim> Q = svd.rotate(z);
              add_outer(Q, Q, value, A);
            }
        }
      else
        {
          std::array<Tensor<2, dim>, dim> D;
          for (unsigned int a = 0; a < dim; ++a)
            {
              Tensor<1, dim> e;
              e[a] = 1.0;
              D[a] = svd.rotate(e);
            }
          for (unsigned int a = 0; a < dim; ++a)
            for (unsigned int b = 0; b < dim; ++b)
              add_outer(D[a], D[b], eig.scaling_hessian[a][b], A);
        }

      // Twist and flip pairs.
      for (unsigned int p = 0; p < n_pairs<dim>; ++p)
        {
          const PairIndices ij = pair<dim>(p);
          const double      lt = clamp(eig.twist[p]);
          const double      lf = clamp(eig.flip[p]);
          if (lt != 0.0)
            {
              const Tensor<2, dim> T = twist_matrix(svd, ij.i, ij.j);
              add_outer(T, T, lt, A);
            }
          if (lf != 0.0)
            {
              const Tensor<2, dim> L = flip_matrix(svd, ij.i, ij.j);
              add_outer(L, L, lf, A);
            }
        }
      return A;
    }

#define VBE_INSTANTIATE(dim)                                                  \
  template PairIndices    pair<dim>(const unsigned int);                      \
  template Tensor<2, dim> cofactor<dim>(const Tensor<2, dim> &);              \
  template void           add_determinant_hessian<dim>(const Tensor<2, dim> &, \
                                                       const double,           \
                                                       Tensor<4, dim> &);      \
  template void           add_outer<dim>(const Tensor<2, dim> &,              \
                                         const Tensor<2, dim> &,              \
                                         const double,                        \
                                         Tensor<4, dim> &);                   \
  template struct SignedSVD<dim>;                                             \
  template SignedSVD<dim> signed_svd<dim>(const Tensor<2, dim> &);            \
  template Tensor<2, dim> twist_matrix<dim>(const SignedSVD<dim> &,           \
                                            const unsigned int,               \
                                            const unsigned int);              \
  template Tensor<2, dim> flip_matrix<dim>(const SignedSVD<dim> &,            \
                                           const unsigned int,                \
                                           const unsigned int);               \
  template Tensor<4, dim> tangent_from_eigensystem<dim>(                      \
    const SignedSVD<dim> &, const SingularValueEigensystem<dim> &, const bool);

    VBE_INSTANTIATE(2)
    VBE_INSTANTIATE(3)
#undef VBE_INSTANTIATE
  } // namespace material_tools
} // namespace vbe
