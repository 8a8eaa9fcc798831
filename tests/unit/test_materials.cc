// Unit tests of the material models: derivatives against finite differences,
// rest state, invariance, small-strain limit, symmetry, analytic projected
// tangents. Every test runs over every registered model in 2D and 3D.

#include <vbe/material/isotropic_tools.h>
#include <vbe/material/material_registry.h>
#include <vbe/material/tangent_projection.h>

#include <deal.II/base/tensor.h>

#include <Eigen/Dense>

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace
{
  using dealii::Tensor;
  using vbe::ElasticConstants;
  using vbe::Material;

  ElasticConstants
  constants(const double nu = 0.3)
  {
    ElasticConstants c;
    c.youngs_modulus = 1e6;
    c.poissons_ratio = nu;
    return c;
  }

  template <int dim>
  std::unique_ptr<Material<dim>>
  make(const std::string &name, const double nu = 0.3)
  {
    return vbe::create_material<dim>(name, constants(nu));
  }

  template <int dim>
  Tensor<2, dim>
  identity()
  {
    Tensor<2, dim> I;
    for (unsigned int i = 0; i < dim; ++i)
      I[i][i] = 1.0;
    return I;
  }

  template <int dim>
  Tensor<2, dim>
  random_matrix(std::mt19937 &rng)
  {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    Tensor<2, dim>                         X;
    for (unsigned int i = 0; i < dim; ++i)
      for (unsigned int j = 0; j < dim; ++j)
        X[i][j] = u(rng);
    return X;
  }

  /** A uniformly random rotation (det = +1). */
  template <int dim>
  Tensor<2, dim>
  random_rotation(std::mt19937 &rng)
  {
    Tensor<2, dim> Q;
    if constexpr (dim == 2)
      {
        std::uniform_real_distribution<double> angle(-M_PI, M_PI);
        const double                           t = angle(rng);
        Q[0][0] = std::cos(t);
        Q[0][1] = -std::sin(t);
        Q[1][0] = std::sin(t);
        Q[1][1] = std::cos(t);
      }
    else
      {
        // Unit quaternion from four Gaussians.
        std::normal_distribution<double> n(0.0, 1.0);
        double                           w = n(rng), x = n(rng), y = n(rng),
               z = n(rng);
        const double r = std::sqrt(w * w + x * x + y * y + z * z);
        w /= r, x /= r, y /= r, z /= r;
        Q[0][0] = 1 - 2 * (y * y + z * z);
        Q[0][1] = 2 * (x * y - w * z);
        Q[0][2] = 2 * (x * z + w * y);
        Q[1][0] = 2 * (x * y + w * z);
        Q[1][1] = 1 - 2 * (x * x + z * z);
        Q[1][2] = 2 * (y * z - w * x);
        Q[2][0] = 2 * (x * z - w * y);
        Q[2][1] = 2 * (y * z + w * x);
        Q[2][2] = 1 - 2 * (x * x + y * y);
      }
    return Q;
  }

  /**
   * Q1 diag(s) Q2^T with s_a in [lo, hi], |s_a - s_b| >= 0.1 and
   * det in [0.3, 3]. The separation keeps fixed_corotated away from the set
   * sigma_i + sigma_j = 0 (signed) where dR/dF is singular, and from
   * repeated singular values where the SVD basis is not unique.
   */
  template <int dim>
  Tensor<2, dim>
  stretch(std::mt19937 &rng, const double lo, const double hi, const bool invert)
  {
    std::uniform_real_distribution<double> u(lo, hi);
    Tensor<1, dim>                         s;
    for (;;)
      {
        double det = 1.0, gap = 1e10;
        for (unsigned int a = 0; a < dim; ++a)
          {
            s[a] = u(rng);
            det *= s[a];
            for (unsigned int b = 0; b < a; ++b)
              gap = std::min(gap, std::abs(s[a] - s[b]));
          }
        if (gap >= 0.1 && det >= 0.3 && det <= 3.0)
          break;
      }
    if (invert)
      {
        // A reflection times a stretch; negate a random singular value (not
        // necessarily the smallest one, the signed SVD must sort it out).
        std::uniform_int_distribution<unsigned int> which(0, dim - 1);
        s[which(rng)] *= -1.0;
      }
    Tensor<2, dim> D;
    for (unsigned int a = 0; a < dim; ++a)
      D[a][a] = s[a];
    return random_rotation<dim>(rng) * D * transpose(random_rotation<dim>(rng));
  }

  enum class Regime
  {
    near_identity, ///< I + 0.1 * random
    far,           ///< rotation * stretch, det in [0.3, 3]
    inverted,      ///< rotation * reflection * stretch, det in [-3, -0.3]
    compressed     ///< rotation * stretch with all sigma in [0.45, 0.8]
  };

  const char *
  regime_name(const Regime r)
  {
    switch (r)
      {
        case Regime::near_identity:
          return "near identity";
        case Regime::far:
          return "far from identity";
        case Regime::inverted:
          return "inverted";
        default:
          return "compressed";
      }
  }

  template <int dim>
  Tensor<2, dim>
  sample(std::mt19937 &rng, const Regime r)
  {
    switch (r)
      {
        case Regime::near_identity:
          return identity<dim>() + 0.1 * random_matrix<dim>(rng);
        case Regime::far:
          return stretch<dim>(rng, 0.5, 1.8, false);
        case Regime::inverted:
          return stretch<dim>(rng, 0.5, 1.8, true);
        default:
          {
            // sigma_a in [0.45 + 0.15 a, 0.5 + 0.15 a]: strongly compressed,
            // separated by >= 0.1.
            std::uniform_real_distribution<double> u(0.0, 0.05);
            Tensor<2, dim>                         D;
            for (unsigned int a = 0; a < dim; ++a)
              D[a][a] = 0.45 + 0.15 * a + u(rng);
            return random_rotation<dim>(rng) * D *
                   transpose(random_rotation<dim>(rng));
          }
      }
  }

  /** Regimes a model can be evaluated in. */
  template <int dim>
  std::vector<Regime>
  regimes(const Material<dim> &m)
  {
    std::vector<Regime> r = {Regime::near_identity, Regime::far};
    if (m.defined_for_inverted())
      r.push_back(Regime::inverted);
    return r;
  }

  /** Central differences of psi: h^2 truncation, eps psi / h round-off. */
  template <int dim>
  Tensor<2, dim>
  fd_stress(const Material<dim> &m, const Tensor<2, dim> &F, const double h)
  {
    Tensor<2, dim> P;
    for (unsigned int i = 0; i < dim; ++i)
      for (unsigned int J = 0; J < dim; ++J)
        {
          Tensor<2, dim> Fp = F, Fm = F;
          Fp[i][J] += h;
          Fm[i][J] -= h;
          P[i][J] = (m.energy_density(Fp) - m.energy_density(Fm)) / (2.0 * h);
        }
    return P;
  }

  template <int dim>
  Tensor<4, dim>
  fd_tangent(const Material<dim> &m, const Tensor<2, dim> &F, const double h)
  {
    Tensor<4, dim> A;
    for (unsigned int k = 0; k < dim; ++k)
      for (unsigned int L = 0; L < dim; ++L)
        {
          Tensor<2, dim> Fp = F, Fm = F;
          Fp[k][L] += h;
          Fm[k][L] -= h;
          const Tensor<2, dim> dP =
            (m.first_piola_stress(Fp) - m.first_piola_stress(Fm)) / (2.0 * h);
          for (unsigned int i = 0; i < dim; ++i)
            for (unsigned int J = 0; J < dim; ++J)
              A[i][J][k][L] = dP[i][J];
        }
    return A;
  }

  template <int dim>
  Eigen::VectorXd
  eigenvalues(const Tensor<4, dim> &A)
  {
    Eigen::MatrixXd M(dim * dim, dim * dim);
    for (unsigned int i = 0; i < dim; ++i)
      for (unsigned int J = 0; J < dim; ++J)
        for (unsigned int k = 0; k < dim; ++k)
          for (unsigned int L = 0; L < dim; ++L)
            M(i * dim + J, k * dim + L) = A[i][J][k][L];
    return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(
             0.5 * (M + M.transpose()), Eigen::EigenvaluesOnly)
      .eigenvalues();
  }

  // ---------------------------------------------------------------------
  // The checks, one template per property.

  // Step h = 1e-6 ||F||: central differences have truncation error
  // ~h^2 |psi'''| ~ 1e-12 and round-off ~1e-16 |psi| / h ~ 1e-10 relative to
  // the derivative, so 1e-6 leaves four orders of margin while a wrong
  // derivative (e.g. a missing term) gives errors of order 1e-2 .. 1.
  constexpr double fd_relative_step = 1e-6;
  constexpr double fd_tolerance     = 1e-6;

  template <int dim>
  void
  check_stress_fd(const std::string &name)
  {
    const auto   m = make<dim>(name);
    std::mt19937 rng(1234 + dim);
    for (const Regime r : regimes(*m))
      for (unsigned int n = 0; n < 5; ++n)
        {
          const Tensor<2, dim> F = sample<dim>(rng, r);
          SCOPED_TRACE(std::string(regime_name(r)) + ", det F = " +
                       std::to_string(determinant(F)));
          const Tensor<2, dim> P  = m->first_piola_stress(F);
          const Tensor<2, dim> Pf = fd_stress(*m, F, fd_relative_step * F.norm());
          EXPECT_LT((P - Pf).norm(), fd_tolerance * P.norm());
        }
  }

  template <int dim>
  void
  check_tangent_fd(const std::string &name)
  {
    const auto   m = make<dim>(name);
    std::mt19937 rng(4321 + dim);
    for (const Regime r : regimes(*m))
      for (unsigned int n = 0; n < 5; ++n)
        {
          const Tensor<2, dim> F = sample<dim>(rng, r);
          SCOPED_TRACE(std::string(regime_name(r)) + ", det F = " +
                       std::to_string(determinant(F)));
          const Tensor<4, dim> A  = m->tangent(F);
          const Tensor<4, dim> Af = fd_tangent(*m, F, fd_relative_step * F.norm());
          EXPECT_LT((A - Af).norm(), fd_tolerance * A.norm());

          // stress_and_tangent is an optimised path: it must agree with the
          // separate calls to round-off.
          Tensor<2, dim> P2;
          Tensor<4, dim> A2;
          m->stress_and_tangent(F, P2, A2);
          const Tensor<2, dim> P = m->first_piola_stress(F);
          EXPECT_LE((P2 - P).norm(), 1e-12 * P.norm());
          EXPECT_LE((A2 - A).norm(), 1e-12 * A.norm());
        }
  }

  template <int dim>
  void
  check_rest_state(const std::string &name)
  {
    // psi and P at F = I are sums of O(1) terms times mu, lambda, so they
    // vanish to ~1e-15 (mu + lambda); 1e-12 mu flags any missing constant.
    for (const double nu : {0.3, 0.45})
      {
        const auto   m  = make<dim>(name, nu);
        const double mu = constants(nu).lame_mu();
        EXPECT_NEAR(m->energy_density(identity<dim>()), 0.0, 1e-12 * mu);
        EXPECT_LE(m->first_piola_stress(identity<dim>()).norm(), 1e-12 * mu);
      }
  }

  // psi(QF) and psi(F) differ only by round-off of ~100 flops on terms of
  // size |psi| + mu (+ lambda), hence 1e-10 (|psi| + mu + lambda).
  template <int dim>
  double
  invariance_tolerance(const double psi, const double nu = 0.3)
  {
    return 1e-10 *
           (std::abs(psi) + constants(nu).lame_mu() + constants(nu).lame_lambda());
  }

  template <int dim>
  void
  check_frame_indifference(const std::string &name)
  {
    const auto   m = make<dim>(name);
    std::mt19937 rng(77 + dim);
    for (const Regime r : regimes(*m))
      for (unsigned int n = 0; n < 5; ++n)
        {
          const Tensor<2, dim> F   = sample<dim>(rng, r);
          const Tensor<2, dim> Q   = random_rotation<dim>(rng);
          const double         psi = m->energy_density(F);
          SCOPED_TRACE(regime_name(r));
          EXPECT_NEAR(m->energy_density(Q * F), psi, invariance_tolerance<dim>(psi));
        }
  }

  template <int dim>
  void
  check_isotropy(const std::string &name)
  {
    const auto   m = make<dim>(name);
    std::mt19937 rng(99 + dim);
    for (const Regime r : regimes(*m))
      for (unsigned int n = 0; n < 5; ++n)
        {
          const Tensor<2, dim> F   = sample<dim>(rng, r);
          const Tensor<2, dim> Q   = random_rotation<dim>(rng);
          const double         psi = m->energy_density(F);
          SCOPED_TRACE(regime_name(r));
          EXPECT_NEAR(m->energy_density(F * Q), psi, invariance_tolerance<dim>(psi));
        }
  }

  template <int dim>
  void
  check_small_strain_limit(const std::string &name)
  {
    for (const double nu : {0.3, 0.45})
      {
        const auto   m   = make<dim>(name, nu);
        const auto   lin = make<dim>("linear", nu);
        std::mt19937 rng(2024 + dim);
        for (unsigned int n = 0; n < 3; ++n)
          {
            const Tensor<2, dim> H = random_matrix<dim>(rng);
            const auto rel_diff    = [&](const double s) {
              const Tensor<2, dim> F  = identity<dim>() + s * H;
              const double         pl = lin->energy_density(F);
              return std::abs(m->energy_density(F) - pl) / pl;
            };
            const double r3 = rel_diff(1e-3), r4 = rel_diff(1e-4);
            SCOPED_TRACE("nu = " + std::to_string(nu) +
                         ", rel diff at s = 1e-3: " + std::to_string(r3) +
                         ", at 1e-4: " + std::to_string(r4));
            // psi - psi_lin = O(s^3) and psi_lin = O(s^2): the relative
            // difference is c s with c = O(1) for a nonlinear model. A wrong
            // Lamé mapping gives an O(1) relative difference that does not
            // shrink with s. The ratio r3 / r4 is 10 (1 + O(s)); [7, 13]
            // leaves room for the O(s^2) term and round-off (~1e-8 here).
            EXPECT_LT(r3, 1e-2);
            EXPECT_GT(r3 / r4, 7.0);
            EXPECT_LT(r3 / r4, 13.0);
          }

        // Tangents at I are sums of O(1) terms times mu, lambda: they agree
        // to round-off (1e-15); 1e-8 as required.
        const Tensor<4, dim> A   = m->tangent(identity<dim>());
        const Tensor<4, dim> A_l = lin->tangent(identity<dim>());
        EXPECT_LE((A - A_l).norm(), 1e-8 * A_l.norm()) << "nu = " << nu;
      }
  }

  template <int dim>
  void
  check_major_symmetry(const std::string &name)
  {
    const auto   m = make<dim>(name);
    std::mt19937 rng(555 + dim);
    for (const Regime r : regimes(*m))
      for (unsigned int n = 0; n < 5; ++n)
        {
          const Tensor<2, dim> F = sample<dim>(rng, r);
          const Tensor<4, dim> A = m->tangent(F);
          double               asym = 0.0;
          for (unsigned int i = 0; i < dim; ++i)
            for (unsigned int J = 0; J < dim; ++J)
              for (unsigned int k = 0; k < dim; ++k)
                for (unsigned int L = 0; L < dim; ++L)
                  asym = std::max(asym, std::abs(A[i][J][k][L] - A[k][L][i][J]));
          // A symmetric formula evaluated in floating point: round-off only.
          EXPECT_LE(asym, 1e-12 * A.norm()) << regime_name(r);
        }
  }

  template <int dim>
  void
  check_inverted_energy(const std::string &name)
  {
    const auto   m = make<dim>(name);
    std::mt19937 rng(31 + dim);
    for (unsigned int n = 0; n < 5; ++n)
      {
        const Tensor<2, dim> F   = sample<dim>(rng, Regime::inverted);
        const double         psi = m->energy_density(F);
        if (m->defined_for_inverted())
          EXPECT_TRUE(std::isfinite(psi));
        else
          EXPECT_EQ(psi, std::numeric_limits<double>::infinity());
      }
    // A singular F as well (J = 0).
    Tensor<2, dim> F = identity<dim>();
    F[dim - 1][dim - 1] = 0.0;
    if (m->defined_for_inverted())
      EXPECT_TRUE(std::isfinite(m->energy_density(F)));
    else
      EXPECT_EQ(m->energy_density(F), std::numeric_limits<double>::infinity());
  }

  template <int dim>
  void
  check_analytic_projection(const std::string &name)
  {
    for (const double nu : {0.3, 0.45})
      {
        const auto m = make<dim>(name, nu);
        if (!m->has_analytic_projected_tangent())
          {
            EXPECT_THROW(m->projected_tangent(identity<dim>()), std::logic_error);
            continue;
          }
        std::mt19937 rng(888 + dim);
        unsigned int n_indefinite = 0;
        for (const Regime r : {Regime::near_identity,
                               Regime::far,
                               Regime::inverted,
                               Regime::compressed})
          for (unsigned int n = 0; n < 5; ++n)
            {
              const Tensor<2, dim> F = sample<dim>(rng, r);
              const Tensor<4, dim> A = m->tangent(F);
              if (eigenvalues(A).minCoeff() < -1e-8 * A.norm())
                ++n_indefinite;
              const Tensor<4, dim> P_num = vbe::project_tangent_to_psd(A);
              const Tensor<4, dim> P_ana = m->projected_tangent(F);
              // Two exact eigen-decompositions of the same matrix: they agree
              // to round-off amplified by the eigenvalue gaps (~1e-14 here);
              // 1e-8 relative as required.
              EXPECT_LE((P_ana - P_num).norm(), 1e-8 * A.norm())
                << regime_name(r) << ", nu = " << nu;
            }
        // Otherwise the test would not exercise the clamping at all.
        EXPECT_GT(n_indefinite, 0u) << "nu = " << nu;
      }
  }

  /** The compact tangent (what the matrix-free Hessian caches) expands to
   * tangent(F): the same formula summed in a different order, so they agree
   * to round-off (1e-12 relative), where a wrong sign or index swap is off
   * by O(1). */
  template <int dim>
  void
  check_compact_tangent(const std::string &name)
  {
    const auto m = make<dim>(name);
    // The models whose tangent has the form: the test is not vacuous.
    if (name == "neo_hookean" || name == "linear")
      EXPECT_TRUE(m->has_compact_tangent()) << name;
    if (!m->has_compact_tangent())
      {
        EXPECT_THROW(m->compact_tangent(identity<dim>()), std::logic_error);
        return;
      }
    std::mt19937 rng(515 + dim);
    for (const Regime r : regimes(*m))
      for (unsigned int n = 0; n < 5; ++n)
        {
          const Tensor<2, dim> F = sample<dim>(rng, r);
          const Tensor<4, dim> A = m->tangent(F);
          EXPECT_LE((m->compact_tangent(F).expand() - A).norm(),
                    1e-12 * A.norm())
            << regime_name(r);
        }
  }

  // ---------------------------------------------------------------------
  // Parametrisation over (registered model, dim).

  struct ModelCase
  {
    std::string name;
    int         dim;
  };

  std::vector<ModelCase>
  all_cases()
  {
    std::vector<ModelCase> cases;
    for (const auto &info : vbe::registered_materials())
      for (const int dim : {2, 3})
        cases.push_back({info.name, dim});
    return cases;
  }

  class MaterialModels : public ::testing::TestWithParam<ModelCase>
  {};

#define VBE_FOR_DIM(check)                \
  do                                      \
    {                                     \
      const ModelCase &c = GetParam();    \
      if (c.dim == 2)                     \
        check<2>(c.name);                 \
      else                                \
        check<3>(c.name);                 \
    }                                     \
  while (false)

  TEST_P(MaterialModels, NameMatchesRegistry)
  {
    const ModelCase &c = GetParam();
    if (c.dim == 2)
      EXPECT_EQ(make<2>(c.name)->name(), c.name);
    else
      EXPECT_EQ(make<3>(c.name)->name(), c.name);
  }

  TEST_P(MaterialModels, StressMatchesEnergyFiniteDifferences)
  {
    VBE_FOR_DIM(check_stress_fd);
  }

  TEST_P(MaterialModels, TangentMatchesStressFiniteDifferences)
  {
    VBE_FOR_DIM(check_tangent_fd);
  }

  TEST_P(MaterialModels, RestStateHasZeroEnergyAndStress)
  {
    VBE_FOR_DIM(check_rest_state);
  }

  TEST_P(MaterialModels, FrameIndifference)
  {
    // `linear` is only invariant under infinitesimal rotations; see
    // MaterialLinear.InvariantOnlyUnderInfinitesimalRotations.
    if (GetParam().name == "linear")
      GTEST_SKIP() << "linear is not frame indifferent (tested separately)";
    VBE_FOR_DIM(check_frame_indifference);
  }

  TEST_P(MaterialModels, Isotropy)
  {
    if (GetParam().name == "linear")
      GTEST_SKIP() << "linear is not invariant under finite rotations";
    VBE_FOR_DIM(check_isotropy);
  }

  TEST_P(MaterialModels, SmallStrainLimitIsLinear)
  {
    // Comparing `linear` with itself would be a tautology.
    if (GetParam().name == "linear")
      GTEST_SKIP() << "reference model";
    VBE_FOR_DIM(check_small_strain_limit);
  }

  TEST_P(MaterialModels, TangentHasMajorSymmetry)
  {
    VBE_FOR_DIM(check_major_symmetry);
  }

  TEST_P(MaterialModels, EnergyAtInvertedDeformation)
  {
    VBE_FOR_DIM(check_inverted_energy);
  }

  TEST_P(MaterialModels, AnalyticProjectedTangentMatchesNumericalProjection)
  {
    VBE_FOR_DIM(check_analytic_projection);
  }

  TEST_P(MaterialModels, CompactTangentIsTheTangent)
  {
    VBE_FOR_DIM(check_compact_tangent);
  }

  INSTANTIATE_TEST_SUITE_P(Registered,
                           MaterialModels,
                           ::testing::ValuesIn(all_cases()),
                           [](const ::testing::TestParamInfo<ModelCase> &info) {
                             return info.param.name + "_" +
                                    std::to_string(info.param.dim) + "d";
                           });

  // ---------------------------------------------------------------------
  // Registry and model-specific tests.

  TEST(MaterialRegistry, ModelsInDocumentedOrder)
  {
    std::vector<std::string> names;
    for (const auto &info : vbe::registered_materials())
      {
        names.push_back(info.name);
        EXPECT_FALSE(info.description.empty());
      }
    const std::vector<std::string> expected = {
      "linear",          "stvk",
      "neo_hookean",     "stable_neo_hookean",
      "fixed_corotated", "decoupled_neo_hookean"};
    EXPECT_EQ(names, expected);
    EXPECT_EQ(vbe::material_selection_pattern(),
              "linear|stvk|neo_hookean|stable_neo_hookean|fixed_corotated|"
              "decoupled_neo_hookean");
  }

  TEST(MaterialRegistry, UnknownNameThrows)
  {
    EXPECT_THROW(vbe::create_material<2>("mooney_rivlin", constants()),
                 std::invalid_argument);
    EXPECT_THROW(vbe::create_material<3>("", constants()), std::invalid_argument);
  }

  // psi_lin(F + sW) = psi_lin(F) for skew W exactly (eps is unchanged), but
  // psi_lin(Q) > 0 for a finite rotation Q: with eps = sym(Q - I) = O(t^2)
  // the energy grows like t^4, so it drops 1e4-fold when t drops 10-fold.
  TEST(MaterialLinear, InvariantOnlyUnderInfinitesimalRotations)
  {
    const auto     m  = make<3>("linear");
    const double   mu = constants().lame_mu();
    std::mt19937   rng(5);
    Tensor<2, 3>   F  = identity<3>() + 0.1 * random_matrix<3>(rng);
    Tensor<2, 3>   W  = random_matrix<3>(rng);
    W                 = 0.5 * (W - transpose(W));
    const double psi = m->energy_density(F);
    EXPECT_NEAR(m->energy_density(F + 0.3 * W), psi, 1e-12 * mu);

    const auto rotation_energy = [&](const double t) {
      Tensor<2, 3> Q = identity<3>();
      Q[0][0] = Q[1][1] = std::cos(t);
      Q[0][1]           = -std::sin(t);
      Q[1][0]           = std::sin(t);
      return m->energy_density(Q);
    };
    EXPECT_GT(rotation_energy(0.5), 1e-3 * mu); // not frame indifferent
    EXPECT_NEAR(rotation_energy(0.1) / rotation_energy(0.01), 1e4, 1e2);
  }

  // The signed SVD must give the rotation closest to F also for det F < 0:
  // psi - lambda/2 (J - 1)^2 = mu min_{R in SO(dim)} |F - R|^2. Check against
  // many random rotations, and the closed form for a reflection. (Negating
  // the wrong singular value, e.g. the largest, raises |F - R|^2 by
  // 4 (sigma_max - sigma_min) >= 0.4 here, which random rotations expose.)
  template <int dim>
  void
  check_closest_rotation()
  {
    const auto     m      = make<dim>("fixed_corotated");
    const double   mu     = constants().lame_mu();
    const double   lambda = constants().lame_lambda();
    std::mt19937   rng(3 + dim);
    for (unsigned int n = 0; n < 5; ++n)
      {
        const Tensor<2, dim> F = sample<dim>(rng, Regime::inverted);
        const double         J = determinant(F);
        const double dev = (m->energy_density(F) - 0.5 * lambda * (J - 1) * (J - 1)) / mu;
        // R from P = 2 mu (F - R) + lambda (J - 1) cof F is not exposed;
        // compare with many rotations instead.
        for (unsigned int q = 0; q < 2000; ++q)
          {
            const Tensor<2, dim> Q = random_rotation<dim>(rng);
            EXPECT_LE(dev, (F - Q).norm_square() * (1 + 1e-12));
          }
      }
    // F = diag(1, .., 1, -1): closest rotation I, |F - I|^2 = 4.
    Tensor<2, dim> F    = identity<dim>();
    F[dim - 1][dim - 1] = -1.0;
    EXPECT_NEAR(m->energy_density(F), 4 * mu + 2 * lambda, 1e-12 * mu);
  }

  TEST(MaterialFixedCorotated, UsesClosestRotationForInvertedF)
  {
    check_closest_rotation<2>();
    check_closest_rotation<3>();
  }

  // The shared kinematic tools, checked on psi = det F, whose derivatives are
  // known independently: cof F = J F^-T, and the singular-value eigensystem
  // of det F (scaling block d^2 J / d sigma_a d sigma_b = sigma_k off the
  // diagonal, twist sigma_k, flip -sigma_k) must rebuild the explicit
  // d^2 J / dF^2 exactly (unclamped), also for inverted F.
  template <int dim>
  void
  check_determinant_tools()
  {
    namespace mt = vbe::material_tools;
    std::mt19937 rng(17 + dim);
    for (const Regime r : {Regime::near_identity, Regime::far, Regime::inverted})
      for (unsigned int n = 0; n < 5; ++n)
        {
          const Tensor<2, dim> F = sample<dim>(rng, r);
          const double         J = determinant(F);
          EXPECT_LE((mt::cofactor(F) - J * transpose(invert(F))).norm(),
                    1e-13 * mt::cofactor(F).norm());

          const auto svd = mt::signed_svd(F);
          EXPECT_LE((svd.rotate(svd.sigma) - F).norm(), 1e-13 * F.norm());
          EXPECT_NEAR(determinant(svd.U), 1.0, 1e-13);
          EXPECT_NEAR(determinant(svd.V), 1.0, 1e-13);
          mt::SingularValueEigensystem<dim> eig;
          for (unsigned int a = 0; a < dim; ++a)
            for (unsigned int b = 0; b < dim; ++b)
              eig.scaling_hessian[a][b] =
                (a == b) ? 0.0 : mt::product_except(svd.sigma, a, b);
          for (unsigned int p = 0; p < mt::n_pairs<dim>; ++p)
            {
              const auto ij = mt::pair<dim>(p);
              eig.twist[p]  = mt::product_except(svd.sigma, ij.i, ij.j);
              eig.flip[p]   = -eig.twist[p];
            }
          Tensor<4, dim> H;
          mt::add_determinant_hessian(F, 1.0, H);
          const Tensor<4, dim> H_eig = mt::tangent_from_eigensystem(svd, eig, false);
          EXPECT_LE((H_eig - H).norm(), 1e-13 * H.norm()) << regime_name(r);
        }
  }

  TEST(MaterialTools, DeterminantDerivativesAndEigensystem)
  {
    check_determinant_tools<2>();
    check_determinant_tools<3>();
  }
} // namespace
