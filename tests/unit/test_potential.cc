// Finite-difference checks of the assembled incremental potential: the
// gradient and Hessian that Newton uses must be the derivatives of the
// energy that the line search measures, with constraints, for every term
// (elastic, inertia, gravity, body force, traction, pressure), on
// hexahedra and on simplices.

#include <vbe/energy/dead_load_terms.h>
#include <vbe/energy/elastic_term.h>
#include <vbe/energy/gravity_term.h>
#include <vbe/energy/incremental_potential.h>
#include <vbe/energy/inertia_term.h>
#include <vbe/fem/discretization.h>
#include <vbe/material/material_registry.h>

#include "box_scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace
{
  using namespace vbe;

  template <int dim>
  Scene
  small_scene(const unsigned int degree,
              const bool         lumped,
              const bool         simplex = false)
  {
    Scene s = vbe_test::neo_hookean_box(
      dim, degree,
      dim == 2 ? "3, 2 : 0, 0 : 1, 0.5 : true" : "2, 1, 1 : 0, 0, 0 : 1, 0.5, 0.4 : true");
    s.discretization.lumped_mass = lumped;
    s.mesh.simplex_generator     = simplex;
    s.loads.gravity.assign(dim, 0.0);
    s.loads.gravity[dim - 1] = -9.81;
    return s;
  }

  void
  fill_random(VectorType &v, std::mt19937 &rng, const double amplitude)
  {
    std::uniform_real_distribution<double> uniform(-amplitude, amplitude);
    for (const auto i : v.locally_owned_elements())
      v[i] = uniform(rng);
    v.compress(dealii::VectorOperation::insert);
  }

  // Loads that vary in space and time, so that a wrong quadrature point,
  // normal or time would show in the derivatives.
  template <int dim>
  std::string
  varying_load()
  {
    return dim == 2 ? "1e3*(1 + y*t); -2e3*x" : "1e3*(1 + y*t); -2e3*x; 5e2*z + t";
  }

  /** The whole potential (elastic, inertia, gravity, body force, traction
   * on x = 1, pressure on y = 0) on a small mesh. */
  template <int dim>
  struct Fixture
  {
    Fixture(const unsigned int degree, const bool lumped, const bool simplex)
      : scene(small_scene<dim>(degree, lumped, simplex))
      , disc(vbe::discretization_settings(scene), MPI_COMM_WORLD)
      , potential(disc)
    {
      std::map<dealii::types::material_id, std::shared_ptr<const Material<dim>>>
        models;
      models[0] = create_material<dim>("neo_hookean",
                                       scene.materials[0].constants);
      const std::map<dealii::types::material_id, double> rho = {{0, 1000.0}};
      auto inertia = std::make_shared<InertiaTerm<dim>>(disc, rho, lumped);
      VectorType chi;
      disc.reinit_vector(chi);
      std::mt19937 rng(42);
      fill_random(chi, rng, 0.02);
      inertia->set_step(0.01, chi);
      dealii::Tensor<1, dim> g;
      g[dim - 1] = -9.81;
      potential.add_term(std::make_shared<ElasticTerm<dim>>(models));
      potential.add_term(inertia);
      potential.add_term(std::make_shared<GravityTerm<dim>>(g, rho));
      const std::vector<std::shared_ptr<DeadLoadTerm<dim>>> loads = {
        std::make_shared<BodyForceTerm<dim>>(disc, varying_load<dim>(), true),
        std::make_shared<SurfaceLoadTerm<dim>>(
          disc, SurfaceLoadTerm<dim>::Kind::traction,
          std::vector<dealii::types::boundary_id>{1}, varying_load<dim>(), true),
        std::make_shared<SurfaceLoadTerm<dim>>(
          disc, SurfaceLoadTerm<dim>::Kind::pressure,
          std::vector<dealii::types::boundary_id>{2}, "3e3*(x + t)", true)};
      for (const auto &load : loads)
        {
          load->set_time(0.7);
          potential.add_term(load);
        }
    }

    Scene                     scene;
    Discretization<dim>       disc;
    IncrementalPotential<dim> potential;
  };

  template <int dim>
  void
  check_derivatives(const unsigned int degree,
                    const bool         lumped,
                    const bool         simplex = false)
  {
    Fixture<dim> f(degree, lumped, simplex);
    auto        &disc = f.disc;
    std::mt19937 rng(7);

    VectorType u, d, g, g_plus, g_minus, Hd, work;
    for (VectorType *v : {&u, &d, &g, &g_plus, &g_minus, &Hd, &work})
      disc.reinit_vector(*v);
    MatrixType H;
    disc.reinit_matrix(H);

    // A deformation far from rest (|grad u| ~ 0.1-0.3) that keeps J > 0;
    // the simplices of a split hexahedron are about a third as wide.
    fill_random(u, rng, simplex ? 0.01 : 0.03);
    disc.apply_boundary_values(0.0, u);
    fill_random(d, rng, 1.0);
    disc.homogeneous_constraints.set_zero(d);

    const PotentialValue at_u =
      f.potential.evaluate(u, EvaluationLevel::hessian, &g, &H);
    ASSERT_TRUE(at_u.feasible);
    ASSERT_GT(at_u.min_J, 0.3);

    // Central differences: truncation O(h^2 |E'''|), round-off
    // O(eps |E| / h); h = 1e-6 (displacements are O(1e-2) m) balances them
    // far below the 1e-6 relative tolerance.
    const double h = 1e-6;
    work           = u;
    work.add(h, d);
    const double E_plus = f.potential.evaluate(work, EvaluationLevel::gradient,
                                               &g_plus).value;
    work = u;
    work.add(-h, d);
    const double E_minus =
      f.potential.evaluate(work, EvaluationLevel::gradient, &g_minus).value;

    const double directional = g * d;
    const double fd          = (E_plus - E_minus) / (2 * h);
    EXPECT_NEAR(fd, directional, 1e-6 * std::abs(directional))
      << "dim " << dim << " degree " << degree << " lumped " << lumped
      << " simplex " << simplex;

    H.vmult(Hd, d);
    VectorType fd_Hd(g_plus);
    fd_Hd -= g_minus;
    fd_Hd /= 2 * h;
    VectorType difference(fd_Hd);
    difference -= Hd;
    EXPECT_LT(difference.l2_norm(), 1e-6 * Hd.l2_norm())
      << "dim " << dim << " degree " << degree << " lumped " << lumped
      << " simplex " << simplex;

    // Constrained rows of the gradient are zero: updates keep the boundary
    // values.
    for (const auto i : g.locally_owned_elements())
      if (disc.homogeneous_constraints.is_constrained(i))
        EXPECT_EQ(g[i], 0.0);

    // The Hessian is symmetric: d2 . H d1 = d1 . H d2.
    VectorType d2, Hd2;
    disc.reinit_vector(d2);
    disc.reinit_vector(Hd2);
    fill_random(d2, rng, 1.0);
    disc.homogeneous_constraints.set_zero(d2);
    H.vmult(Hd2, d2);
    EXPECT_NEAR(d2 * Hd, d * Hd2, 1e-12 * std::abs(d * Hd));
  }

  TEST(IncrementalPotential, DerivativesMatchFiniteDifferences2D)
  {
    check_derivatives<2>(1, false);
    check_derivatives<2>(2, false);
    check_derivatives<2>(2, true);
  }

  TEST(IncrementalPotential, DerivativesMatchFiniteDifferencesSimplex2D)
  {
    check_derivatives<2>(1, false, true);
    check_derivatives<2>(1, true, true);
    check_derivatives<2>(2, false, true);
  }

  TEST(IncrementalPotential, DerivativesMatchFiniteDifferencesSimplex3D)
  {
    check_derivatives<3>(1, false, true);
    check_derivatives<3>(1, true, true);
    check_derivatives<3>(2, false, true);
  }

  TEST(IncrementalPotential, DerivativesMatchFiniteDifferences3D)
  {
    check_derivatives<3>(1, false);
    check_derivatives<3>(2, false);
    check_derivatives<3>(2, true);
  }

  // Exact values for fields the elements reproduce: a homogeneous
  // deformation, a rigid translation.
  template <int dim>
  void
  check_exact_values(const bool lumped, const bool simplex = false)
  {
    Scene scene = small_scene<dim>(simplex && lumped ? 1 : 2, lumped, simplex);
    scene.boundary.clamped_ids.clear(); // let u be any field
    Discretization<dim> disc(vbe::discretization_settings(scene), MPI_COMM_WORLD);
    const double volume = dim == 2 ? 0.5 : 0.5 * 0.4;
    const double rho = 1000, dt = 0.01;
    const auto   model = create_material<dim>("neo_hookean",
                                            scene.materials[0].constants);
    std::map<dealii::types::material_id, std::shared_ptr<const Material<dim>>>
      models{{0, create_material<dim>("neo_hookean",
                                      scene.materials[0].constants)}};
    const std::map<dealii::types::material_id, double> densities{{0, rho}};

    VectorType u, zero;
    disc.reinit_vector(u);
    disc.reinit_vector(zero);

    // u = (F - I) X: W = psi(F) * volume, to quadrature round-off.
    dealii::Tensor<2, dim> F;
    std::string            expr;
    const char            *x[] = {"x", "y", "z"};
    for (unsigned int i = 0; i < dim; ++i)
      {
        std::string row;
        for (unsigned int j = 0; j < dim; ++j)
          {
            F[i][j] = (i == j ? 1.0 : 0.0) + 0.05 * (i + 1) - 0.03 * j;
            row += (j ? " + " : "") + std::to_string(F[i][j] - (i == j)) + "*" + x[j];
          }
        expr += (i ? "; " : "") + row;
      }
    disc.interpolate(expr, u);
    IncrementalPotential<dim> elastic(disc);
    elastic.add_term(std::make_shared<ElasticTerm<dim>>(models));
    // to_string keeps 6 digits: rebuild F from what was interpolated.
    for (unsigned int i = 0; i < dim; ++i)
      for (unsigned int j = 0; j < dim; ++j)
        F[i][j] = (i == j ? 1.0 : 0.0) + std::stod(std::to_string(F[i][j] - (i == j)));
    EXPECT_NEAR(elastic.value(u), model->energy_density(F) * volume,
                1e-10 * model->energy_density(F) * volume);

    // u - chi = c (a translation): inertia = rho V |c|^2 / (2 dt^2), for
    // consistent and lumped mass alike (lumping keeps the total mass).
    dealii::Tensor<1, dim> c;
    std::string            translation;
    for (unsigned int i = 0; i < dim; ++i)
      {
        c[i] = 0.01 * (i + 1);
        translation += (i ? "; " : "") + std::to_string(c[i]);
      }
    disc.interpolate(translation, u);
    auto inertia = std::make_shared<InertiaTerm<dim>>(disc, densities, lumped);
    inertia->set_step(dt, zero);
    IncrementalPotential<dim> kinetic(disc);
    kinetic.add_term(inertia);
    const double expected = rho * volume * (c * c) / (2 * dt * dt);
    EXPECT_NEAR(kinetic.value(u), expected, 1e-12 * expected);

    // Gravity on a translation: -rho V g . c.
    dealii::Tensor<1, dim> g;
    g[dim - 1] = -9.81;
    IncrementalPotential<dim> gravity(disc);
    gravity.add_term(std::make_shared<GravityTerm<dim>>(g, densities));
    EXPECT_NEAR(gravity.value(u), -rho * volume * (g * c),
                1e-12 * rho * volume * std::abs(g * c));

    // Dead loads on the translation, at t = 2: body force b = (100 t, 0,
    // ...) gives -b . c V; a traction (0, 50 t, ...) on the face x = 1 of
    // area A gives -t . c A; a pressure p = 30 t on y = 0 (outward normal
    // -e_y) gives p N . c A = -p c_y A.
    const double time = 2.0;
    const double area_x = volume, // the face x = 1 of a box of length 1
                 area_y = dim == 2 ? 1.0 : 0.4;
    const std::string load_x = dim == 2 ? "100*t; 0" : "100*t; 0; 0";
    const std::string load_y = dim == 2 ? "0; 50*t" : "0; 50*t; 0";
    const auto value_of = [&](const std::shared_ptr<DeadLoadTerm<dim>> &term) {
      term->set_time(time);
      IncrementalPotential<dim> p(disc);
      p.add_term(term);
      return p.value(u);
    };
    using K = typename SurfaceLoadTerm<dim>::Kind;
    EXPECT_NEAR(value_of(std::make_shared<BodyForceTerm<dim>>(disc, load_x, true)),
                -100 * time * c[0] * volume, 1e-12 * 100 * time * c[0] * volume);
    EXPECT_NEAR(value_of(std::make_shared<SurfaceLoadTerm<dim>>(
                  disc, K::traction, std::vector<dealii::types::boundary_id>{1},
                  load_y, true)),
                -50 * time * c[1] * area_x, 1e-12 * 50 * time * c[1] * area_x);
    EXPECT_NEAR(value_of(std::make_shared<SurfaceLoadTerm<dim>>(
                  disc, K::pressure, std::vector<dealii::types::boundary_id>{2},
                  "30*t", true)),
                -30 * time * c[1] * area_y, 1e-12 * 30 * time * c[1] * area_y);
    // A load that does not depend on t is assembled once and kept.
    EXPECT_NEAR(value_of(std::make_shared<BodyForceTerm<dim>>(disc, load_x, false)),
                0.0, 1e-300);
  }

  TEST(IncrementalPotential, ExactValuesForReproducedFields)
  {
    check_exact_values<2>(false);
    check_exact_values<2>(true);
    check_exact_values<3>(false);
    check_exact_values<3>(true);
  }

  TEST(IncrementalPotential, ExactValuesForReproducedFieldsSimplex)
  {
    check_exact_values<2>(false, true);
    check_exact_values<2>(true, true);
    check_exact_values<3>(false, true);
    check_exact_values<3>(true, true);
  }

  // A Neo-Hookean body pushed to J <= 0 is infeasible: +infinity, never a
  // number the line search could accept.
  TEST(IncrementalPotential, InvertedNeoHookeanIsInfeasible)
  {
    Scene scene = small_scene<2>(1, false);
    scene.boundary.clamped_ids.clear();
    Discretization<2> disc(vbe::discretization_settings(scene), MPI_COMM_WORLD);
    std::map<dealii::types::material_id, std::shared_ptr<const Material<2>>>
      models{{0, create_material<2>("neo_hookean", scene.materials[0].constants)}};
    IncrementalPotential<2> potential(disc);
    potential.add_term(std::make_shared<ElasticTerm<2>>(models));
    VectorType u;
    disc.reinit_vector(u);
    disc.interpolate("-2*x; 0", u); // F = diag(-1, 1)
    const PotentialValue e = potential.evaluate(u, EvaluationLevel::value);
    EXPECT_FALSE(e.feasible);
    EXPECT_TRUE(std::isinf(e.value));
    EXPECT_LT(e.min_J, 0.0);
  }
} // namespace

namespace
{
  // The step that reaches J = 0 along u = t (-2 x, 0): F = diag(1 - 2t, 1),
  // so J = 0 at t = 1/2. Neo-Hookean is undefined there and must report
  // that step; fixed corotated is defined for every F, so no term restricts
  // the step and the potential skips the pass (infinity).
  TEST(IncrementalPotential, FeasibleStepOnlyForModelsThatNeedJPositive)
  {
    Scene scene = small_scene<2>(1, false);
    scene.boundary.clamped_ids.clear();
    Discretization<2> disc(vbe::discretization_settings(scene), MPI_COMM_WORLD);
    VectorType        u, dx;
    disc.reinit_vector(u);
    disc.reinit_vector(dx);
    disc.interpolate("-2*x; 0", dx);
    for (const std::string model : {"neo_hookean", "fixed_corotated"})
      {
        std::map<dealii::types::material_id, std::shared_ptr<const Material<2>>>
          models{{0, create_material<2>(model, scene.materials[0].constants)}};
        IncrementalPotential<2> potential(disc);
        potential.add_term(std::make_shared<ElasticTerm<2>>(models));
        const double step = potential.max_feasible_step(u, dx, 1.0);
        if (model == "neo_hookean")
          EXPECT_NEAR(step, 0.5, 1e-12);
        else
          EXPECT_TRUE(std::isinf(step)) << step;
      }
  }
} // namespace

namespace
{
  // A model as it is, but without its compact tangent: the elastic term
  // then assembles the general contraction of the full dP/dF.
  template <int dim>
  class WithoutCompactTangent : public Material<dim>
  {
  public:
    explicit WithoutCompactTangent(std::shared_ptr<const Material<dim>> model)
      : model(std::move(model))
    {}
    std::string
    name() const override
    {
      return model->name();
    }
    bool
    defined_for_inverted() const override
    {
      return model->defined_for_inverted();
    }
    double
    energy_density(const Tensor<2, dim> &F) const override
    {
      return model->energy_density(F);
    }
    Tensor<2, dim>
    first_piola_stress(const Tensor<2, dim> &F) const override
    {
      return model->first_piola_stress(F);
    }
    Tensor<4, dim>
    tangent(const Tensor<2, dim> &F) const override
    {
      return model->tangent(F);
    }

  private:
    std::shared_ptr<const Material<dim>> model;
  };

  // The elastic Hessian of a model with a compact tangent (Neo-Hookean,
  // linear) is assembled by block formulas (CompactCellTangent in
  // src/energy/elastic_term.cc); it must be the general contraction of the
  // same model's full tangent, far from rest and on every element.
  template <int dim>
  void
  check_compact_kernel(const unsigned int degree,
                       const bool         simplex,
                       const std::string &name)
  {
    Scene scene = small_scene<dim>(degree, false, simplex);
    Discretization<dim> disc(vbe::discretization_settings(scene), MPI_COMM_WORLD);
    const std::shared_ptr<const Material<dim>> model =
      create_material<dim>(name, scene.materials[0].constants);
    ASSERT_TRUE(model->has_compact_tangent()) << name;
    IncrementalPotential<dim> compact(disc), general(disc);
    compact.add_term(std::make_shared<ElasticTerm<dim>>(
      std::map<dealii::types::material_id, std::shared_ptr<const Material<dim>>>{
        {0, model}}));
    general.add_term(std::make_shared<ElasticTerm<dim>>(
      std::map<dealii::types::material_id, std::shared_ptr<const Material<dim>>>{
        {0, std::make_shared<WithoutCompactTangent<dim>>(model)}}));

    VectorType u, d, g, H_d, general_d;
    for (VectorType *v : {&u, &d, &g, &H_d, &general_d})
      disc.reinit_vector(*v);
    std::mt19937 rng(11);
    fill_random(u, rng, simplex ? 0.01 : 0.03);
    disc.apply_boundary_values(0.0, u);
    fill_random(d, rng, 1.0);
    disc.homogeneous_constraints.set_zero(d);
    MatrixType H, H_general;
    disc.reinit_matrix(H);
    disc.reinit_matrix(H_general);
    ASSERT_TRUE(compact.evaluate(u, EvaluationLevel::hessian, &g, &H).feasible);
    general.evaluate(u, EvaluationLevel::hessian, &g, &H_general);
    H.vmult(H_d, d);
    H_general.vmult(general_d, d);
    general_d -= H_d;
    // The same sums in another order: round-off of the cell matrices.
    EXPECT_LT(general_d.l2_norm(), 1e-13 * H_d.l2_norm())
      << name << " dim " << dim << " degree " << degree << " simplex "
      << simplex;
  }

  TEST(IncrementalPotential, CompactKernelIsTheGeneralContraction)
  {
    for (const std::string model : {"neo_hookean", "linear"})
      for (const bool simplex : {false, true})
        for (const unsigned int degree : {1u, 2u})
          {
            check_compact_kernel<2>(degree, simplex, model);
            check_compact_kernel<3>(degree, simplex, model);
          }
  }

  // Cells add their matrices at positions in the CSR storage made for one
  // pattern (LocalAssemblyIndices::positions). A matrix of another pattern
  // (more couplings, as contact adds) and then the first one again must get
  // the same Hessian.
  TEST(IncrementalPotential, SameHessianInAnotherPattern)
  {
    Fixture<3>  f(1, false, false);
    auto       &disc = f.disc;
    VectorType  u, d, g, H_d, other_d;
    for (VectorType *v : {&u, &d, &g, &H_d, &other_d})
      disc.reinit_vector(*v);
    std::mt19937 rng(5);
    fill_random(u, rng, 0.03);
    disc.apply_boundary_values(0.0, u);
    fill_random(d, rng, 1.0);
    disc.homogeneous_constraints.set_zero(d);

    std::vector<std::pair<dealii::types::global_dof_index,
                          dealii::types::global_dof_index>>
                extra;
    const auto owned = disc.dof_handler.locally_owned_dofs();
    const auto n     = disc.dof_handler.n_dofs();
    for (const auto i : owned)
      extra.emplace_back(i, (i + n / 2) % n); // far apart: not in a cell
    MatrixType H, other;
    disc.reinit_matrix(H);
    disc.reinit_matrix(other, extra);
    ASSERT_GT(other.n_nonzero_elements(), H.n_nonzero_elements());

    f.potential.evaluate(u, EvaluationLevel::hessian, &g, &H);
    H.vmult(H_d, d);
    for (MatrixType *m : {&other, &H})
      {
        f.potential.evaluate(u, EvaluationLevel::hessian, &g, m);
        m->vmult(other_d, d);
        other_d -= H_d;
        EXPECT_LT(other_d.l2_norm(), 1e-14 * H_d.l2_norm());
      }
  }
} // namespace
