// Unit tests of the numerical PSD projection of tangents and cell matrices.

#include <vbe/material/material_registry.h>
#include <vbe/material/tangent_projection.h>

#include <deal.II/base/tensor.h>
#include <deal.II/lac/full_matrix.h>

#include <Eigen/Dense>

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace
{
  using dealii::Tensor;

  template <int dim>
  Eigen::MatrixXd
  as_matrix(const Tensor<4, dim> &A)
  {
    Eigen::MatrixXd M(dim * dim, dim * dim);
    for (unsigned int i = 0; i < dim; ++i)
      for (unsigned int J = 0; J < dim; ++J)
        for (unsigned int k = 0; k < dim; ++k)
          for (unsigned int L = 0; L < dim; ++L)
            M(i * dim + J, k * dim + L) = A[i][J][k][L];
    return M;
  }

  template <int dim>
  Tensor<4, dim>
  random_tensor(std::mt19937 &rng)
  {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    Tensor<4, dim>                         A;
    for (unsigned int i = 0; i < dim; ++i)
      for (unsigned int J = 0; J < dim; ++J)
        for (unsigned int k = 0; k < dim; ++k)
          for (unsigned int L = 0; L < dim; ++L)
            A[i][J][k][L] = u(rng);
    return A;
  }

  template <int dim>
  Tensor<2, dim>
  rotation(const double t)
  {
    // A rotation about the last axis (about the plane normal in 2D).
    Tensor<2, dim> Q;
    for (unsigned int i = 0; i < dim; ++i)
      Q[i][i] = 1.0;
    Q[0][0] = Q[1][1] = std::cos(t);
    Q[0][1]           = -std::sin(t);
    Q[1][0]           = std::sin(t);
    return Q;
  }

  // Eigen-decompositions are backward stable: residuals ~1e-15 of the
  // largest |eigenvalue|; 1e-10 of it separates round-off from a real error
  // (a missed negative eigenvalue of a random matrix is O(0.1 .. 1) of it).
  constexpr double tolerance = 1e-10;

  template <int dim>
  void
  check_random_tensor_projection()
  {
    std::mt19937 rng(11 + dim);
    for (unsigned int n = 0; n < 10; ++n)
      {
        const Tensor<4, dim> A = random_tensor<dim>(rng);
        // A random nonsymmetric tensor is indefinite and asymmetric: the
        // checker must reject it, so it is not trivially true.
        EXPECT_FALSE(vbe::is_positive_semidefinite(A, tolerance));
        const Tensor<4, dim> P = vbe::project_tangent_to_psd(A);
        EXPECT_TRUE(vbe::is_positive_semidefinite(P, tolerance));

        const Eigen::MatrixXd M = as_matrix(P);
        EXPECT_LE((M - M.transpose()).cwiseAbs().maxCoeff(), tolerance * M.norm());
        const Eigen::VectorXd eig =
          Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(M).eigenvalues();
        EXPECT_GE(eig.minCoeff(), -tolerance * eig.cwiseAbs().maxCoeff());

        // Only negative eigenvalues are removed: P - sym(A) is PSD, and
        // projecting twice changes nothing.
        const Eigen::MatrixXd S = 0.5 * (as_matrix(A) + as_matrix(A).transpose());
        const Eigen::VectorXd d =
          Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(M - S).eigenvalues();
        EXPECT_GE(d.minCoeff(), -tolerance * S.norm());
        EXPECT_LE((vbe::project_tangent_to_psd(P) - P).norm(), tolerance * P.norm());
      }
  }

  TEST(TangentProjection, RandomTensorBecomesSymmetricPsd)
  {
    check_random_tensor_projection<2>();
    check_random_tensor_projection<3>();
  }

  // Neo-Hookean at a moderate stretch (sigma > 1, J > 1) has a positive
  // definite tangent; the projection must return it unchanged.
  template <int dim>
  void
  check_psd_input_unchanged()
  {
    vbe::ElasticConstants c;
    const auto m = vbe::create_material<dim>("neo_hookean", c);
    for (const double t : {0.0, 0.4, -1.1})
      {
        Tensor<2, dim> D;
        for (unsigned int a = 0; a < dim; ++a)
          D[a][a] = 1.02 + 0.03 * a;
        const Tensor<2, dim> F = rotation<dim>(t) * D * transpose(rotation<dim>(0.7 * t));
        const Tensor<4, dim> A = m->tangent(F);
        const Eigen::VectorXd eig =
          Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(as_matrix(A)).eigenvalues();
        ASSERT_GT(eig.minCoeff(), 0.0) << "test precondition: PSD input";
        EXPECT_TRUE(vbe::is_positive_semidefinite(A, tolerance));
        EXPECT_LE((vbe::project_tangent_to_psd(A) - A).norm(), tolerance * A.norm());
      }
  }

  TEST(TangentProjection, PsdTangentIsUnchanged)
  {
    check_psd_input_unchanged<2>();
    check_psd_input_unchanged<3>();
  }

  TEST(TangentProjection, IsPositiveSemidefiniteDetectsViolations)
  {
    Tensor<4, 2> A;
    for (unsigned int i = 0; i < 2; ++i)
      for (unsigned int J = 0; J < 2; ++J)
        A[i][J][i][J] = 1.0;
    EXPECT_TRUE(vbe::is_positive_semidefinite(A, tolerance));
    EXPECT_TRUE(vbe::is_positive_semidefinite(Tensor<4, 2>(), tolerance));
    Tensor<4, 2> B = A;
    B[1][1][1][1]  = -1e-3; // one negative eigenvalue
    EXPECT_FALSE(vbe::is_positive_semidefinite(B, tolerance));
    EXPECT_TRUE(vbe::is_positive_semidefinite(B, 1e-2)); // within tolerance
    Tensor<4, 2> C = A;
    C[0][0][0][1]  = 0.1; // PSD symmetric part, but not symmetric
    EXPECT_FALSE(vbe::is_positive_semidefinite(C, tolerance));
  }

  // Element-level projection: a random symmetric indefinite 24 x 24 matrix
  // (a trilinear hex in 3D) keeps its positive eigenpairs and loses the
  // negative ones.
  TEST(TangentProjection, CellMatrixKeepsPositiveEigenpairs)
  {
    const unsigned int                     n = 24;
    std::mt19937                           rng(42);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    Eigen::MatrixXd                        M(n, n);
    for (unsigned int i = 0; i < n; ++i)
      for (unsigned int j = 0; j < n; ++j)
        M(i, j) = u(rng);
    M = (0.5 * (M + M.transpose())).eval();

    dealii::FullMatrix<double> cell(n, n);
    for (unsigned int i = 0; i < n; ++i)
      for (unsigned int j = 0; j < n; ++j)
        cell(i, j) = M(i, j);
    vbe::project_matrix_to_psd(cell);
    Eigen::MatrixXd P(n, n);
    for (unsigned int i = 0; i < n; ++i)
      for (unsigned int j = 0; j < n; ++j)
        P(i, j) = cell(i, j);

    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> original(M);
    const double scale = original.eigenvalues().cwiseAbs().maxCoeff();
    unsigned int n_negative = 0;
    for (unsigned int m = 0; m < n; ++m)
      {
        const double          value  = original.eigenvalues()(m);
        const Eigen::VectorXd vector = original.eigenvectors().col(m);
        const double expected        = value > 0.0 ? value : 0.0;
        n_negative += value < 0.0;
        EXPECT_LE((P * vector - expected * vector).norm(), tolerance * scale)
          << "eigenvalue " << value;
      }
    ASSERT_GT(n_negative, 0u) << "test precondition: indefinite input";
    EXPECT_LE((P - P.transpose()).cwiseAbs().maxCoeff(), tolerance * scale);
    const Eigen::VectorXd eig =
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(P).eigenvalues();
    EXPECT_GE(eig.minCoeff(), -tolerance * scale);

    // A nonsymmetric matrix is projected through its symmetric part.
    dealii::FullMatrix<double> skewed(n, n), symmetric(n, n);
    for (unsigned int i = 0; i < n; ++i)
      for (unsigned int j = 0; j < n; ++j)
        {
          skewed(i, j)    = M(i, j) + (i < j ? 0.5 : (i > j ? -0.5 : 0.0));
          symmetric(i, j) = M(i, j);
        }
    vbe::project_matrix_to_psd(skewed);
    vbe::project_matrix_to_psd(symmetric);
    for (unsigned int i = 0; i < n; ++i)
      for (unsigned int j = 0; j < n; ++j)
        EXPECT_NEAR(skewed(i, j), symmetric(i, j), tolerance * scale);
  }
} // namespace
