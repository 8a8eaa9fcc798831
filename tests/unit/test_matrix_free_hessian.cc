// The matrix-free Hessian and its multigrid.
//
// Product: H v from the cached quadrature-point tangent must be the
// assembled Hessian times v to round-off, for every registered material,
// with and without the per-quadrature-point projection, with the inertia
// term's mass, at a deformed state (F far from I, J > 0), on Q2 and Q3.
// Both sum the same quadrature points with the same tangent, so they agree
// to the round-off of the sums (1e-12 of |H v|); a wrong index of the
// symmetric storage, a missed JxW, or a mass from the wrong material is
// O(1). Rows are compared off the constraints, with v zero on constrained
// dofs (the subspace Newton's corrections live in); constrained rows are
// the identity in both.
//
// Multigrid: a p-multigrid with a fixed smoother has CG iteration counts
// independent of h: 8x the dofs may add at most 30% + 1 iterations; the
// solution matches MUMPS to the CG tolerance times the condition number.
// With geometric levels (a refined mesh) the same holds, and a coarser
// mesh's operator, its tangent at the iterate interpolated to it, is the
// Hessian discretized on that mesh.

#include <vbe/energy/elastic_term.h>
#include <vbe/energy/incremental_potential.h>
#include <vbe/energy/inertia_term.h>
#include <vbe/energy/matrix_free_hessian.h>
#include <vbe/fem/discretization.h>
#include <vbe/material/material_registry.h>
#include <vbe/solvers/linear/linear_solver.h>
#include <vbe/solvers/linear/matrix_free_multigrid.h>

#include "box_scene.h"

#include <deal.II/base/function_parser.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/multigrid/mg_transfer_global_coarsening.h>
#include <deal.II/numerics/vector_tools_interpolate.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace
{
  using namespace vbe;

  /** A box clamped at x = 0 with one material, inertia, and a state. */
  struct DeformedBox
  {
    DeformedBox(const unsigned int degree,
                const unsigned int cells,
                const std::string &model       = "neo_hookean",
                const bool         deformed    = true,
                const unsigned int refinements = 0)
      : scene(refined(vbe_test::neo_hookean_box(
                        3, degree,
                        std::to_string(2 * cells) + ", " +
                          std::to_string(cells) + ", " + std::to_string(cells) +
                          " : 0, 0, 0 : 1, 0.5, 0.4 : true"),
                      refinements))
      , disc(vbe::discretization_settings(scene), MPI_COMM_WORLD)
      , potential(disc)
    {
      std::map<dealii::types::material_id, std::shared_ptr<const Material<3>>>
        models;
      models[0] = create_material<3>(model, scene.materials[0].constants);
      auto inertia = std::make_shared<InertiaTerm<3>>(
        disc, std::map<dealii::types::material_id, double>{{0, 1000.0}}, false);
      disc.reinit_vector(u);
      if (deformed)
        // Bending, shear and stretch: F far from I, J > 0; zero at x = 0.
        disc.interpolate("0.3*x*y + 0.1*x*x; -0.25*x*x + 0.2*x*z; 0.15*x*y*z",
                         u);
      inertia->set_step(0.01, u);
      potential.add_term(std::make_shared<ElasticTerm<3>>(models));
      potential.add_term(inertia);
    }

    static Scene
    refined(Scene scene, const unsigned int refinements)
    {
      scene.mesh.global_refinements = refinements;
      return scene;
    }

    void
    assemble(const HessianProjection projection)
    {
      VectorType g;
      disc.reinit_vector(g);
      disc.reinit_matrix(hessian);
      potential.evaluate(u, EvaluationLevel::hessian, &g, &hessian, projection);
    }

    /** A vector with entries sin(1 + i) off the constraints, zero on them. */
    VectorType
    free_vector() const
    {
      VectorType v;
      disc.reinit_vector(v);
      for (const auto i : disc.owned_dofs)
        v[i] = std::sin(1.0 + i);
      v.compress(dealii::VectorOperation::insert);
      disc.homogeneous_constraints.set_zero(v);
      return v;
    }

    Scene                   scene;
    Discretization<3>       disc;
    IncrementalPotential<3> potential;
    VectorType              u;
    MatrixType              hessian;
  };

  /**
   * max over the free owned rows |reference - candidate| / max |reference|
   * (over all ranks); @p on_constrained(i, candidate) checks the others.
   * @p candidate is a MatrixFree vector of the same owned dofs.
   */
  template <typename OnConstrained>
  double
  free_row_difference(const dealii::IndexSet                  &owned,
                      const dealii::AffineConstraints<double> &constraints,
                      const VectorType                        &reference,
                      const LevelVector                       &candidate,
                      const OnConstrained                     &on_constrained)
  {
    double       largest = 0, difference = 0;
    unsigned int k = 0;
    for (const auto i : owned)
      {
        const double a = reference[i], b = candidate.local_element(k++);
        if (constraints.is_constrained(i))
          {
            on_constrained(i, b);
            continue;
          }
        largest    = std::max(largest, std::abs(a));
        difference = std::max(difference, std::abs(a - b));
      }
    largest    = dealii::Utilities::MPI::max(largest, MPI_COMM_WORLD);
    difference = dealii::Utilities::MPI::max(difference, MPI_COMM_WORLD);
    EXPECT_GT(largest, 0.0);
    return difference / largest;
  }

  /** max over free owned rows |H v - H_mf v| / max |H v|. */
  double
  product_difference(DeformedBox            &box,
                     const HessianProjection projection,
                     bool                   *compact = nullptr)
  {
    box.assemble(projection);
    MatrixFreeHessian<3> matrix_free(box.potential);
    matrix_free.linearize(box.u, projection);
    if (compact)
      *compact = matrix_free.compact_tangent();
    const VectorType v = box.free_vector();
    VectorType       assembled;
    box.disc.reinit_vector(assembled);
    box.hessian.vmult(assembled, v);

    const unsigned int top = matrix_free.n_levels() - 1;
    LevelVector        src, dst;
    matrix_free.initialize_vector(top, src);
    matrix_free.initialize_vector(top, dst);
    std::copy(v.begin(), v.end(), src.begin());
    matrix_free.vmult(top, dst, src);

    return free_row_difference(
      box.disc.owned_dofs, box.disc.homogeneous_constraints, assembled, dst,
      [&](const auto i, const double b) {
        EXPECT_EQ(b, v[i]) << i; // identity row
      });
  }
} // namespace

TEST(MatrixFreeHessian, ProductIsTheAssembledHessianForEveryMaterial)
{
  for (const auto &info : registered_materials())
    for (const auto projection :
         {HessianProjection::none, HessianProjection::quadrature_point})
      {
        DeformedBox box(2, 2, info.name);
        bool        compact = false;
        EXPECT_LE(product_difference(box, projection, &compact), 1e-12)
          << info.name << (projection == HessianProjection::none ?
                             " unprojected" :
                             " projected");
        // Both caches are checked: the compact one for the models that
        // have it, unprojected.
        EXPECT_EQ(compact, projection == HessianProjection::none &&
                             (info.name == "neo_hookean" ||
                              info.name == "linear"))
          << info.name;
      }
}

TEST(MatrixFreeHessian, ProductIsTheAssembledHessianAtDegreesThreeAndFour)
{
  for (const unsigned int degree : {3u, 4u})
    {
      DeformedBox box(degree, 1, "stable_neo_hookean");
      EXPECT_LE(product_difference(box, HessianProjection::none), 1e-12)
        << degree;
    }
}

// vmult_add (what deal.II's level matrices call) adds H v to what dst
// holds, on every row: the cells' sums on the free rows, v on the
// constrained (identity) rows. The two ways sum the same terms, so they
// agree to round-off; a zeroed dst or an identity row set instead of
// added is O(1).
TEST(MatrixFreeHessian, ProductAddedIsTheProductPlusTheVector)
{
  DeformedBox          box(2, 2);
  MatrixFreeHessian<3> hessian(box.potential);
  hessian.linearize(box.u, HessianProjection::none);
  const unsigned int top = hessian.n_levels() - 1;
  for (const unsigned int level : {0u, top})
    {
      LevelVector v, w, product, added;
      for (auto *x : {&v, &w, &product, &added})
        hessian.initialize_vector(level, *x);
      for (unsigned int k = 0; k < v.locally_owned_size(); ++k)
        {
          v.local_element(k) = std::sin(1.0 + k);
          w.local_element(k) = std::cos(2.0 + k);
        }
      hessian.vmult(level, product, v);
      added = w;
      hessian.vmult_add(level, added, v);
      product += w;
      added -= product;
      EXPECT_GT(product.linfty_norm(), 0.0);
      EXPECT_LE(added.linfty_norm(), 1e-13 * product.linfty_norm()) << level;
    }
}

TEST(MatrixFreeHessian, RefusesWhatItCannotApply)
{
  DeformedBox box(2, 1);
  EXPECT_EQ(MatrixFreeHessian<3>::unsupported_reason(box.potential,
                                                     HessianProjection::none),
            "");
  EXPECT_NE(MatrixFreeHessian<3>::unsupported_reason(box.potential,
                                                     HessianProjection::element),
            "");
  IncrementalPotential<3> lumped(box.disc);
  lumped.add_term(std::make_shared<InertiaTerm<3>>(
    box.disc, std::map<dealii::types::material_id, double>{{0, 1.0}}, true));
  EXPECT_EQ(MatrixFreeHessian<3>::unsupported_reason(lumped,
                                                     HessianProjection::none),
            "the mass is lumped");
  EXPECT_THROW(MatrixFreeHessian<3> refused(lumped), std::invalid_argument);
}

namespace
{
  /** CG iterations of the matrix-free multigrid on the box Hessian, after
   * checking its solution against the assembled matrix and MUMPS. */
  unsigned int
  multigrid_iterations(const unsigned int degree,
                       const unsigned int cells,
                       const unsigned int refinements = 0)
  {
    DeformedBox box(degree, cells, "neo_hookean", false, refinements);
    box.assemble(HessianProjection::none);
    const VectorType b = box.free_vector();
    VectorType       x, x_direct, r;
    box.disc.reinit_vector(x);
    box.disc.reinit_vector(x_direct);
    box.disc.reinit_vector(r);

    LinearSolverParameters parameters;
    parameters.solver             = "cg";
    parameters.relative_tolerance = 1e-10;
    MatrixFreeMultigrid<3> multigrid(box.potential, parameters);
    EXPECT_EQ(multigrid.n_mesh_levels(), refinements);
    multigrid.linearize(box.u, HessianProjection::none);
    EXPECT_TRUE(multigrid.setup(0.0).success);
    const LinearSolveReport solved = multigrid.solve(x, b, 1e-10);
    EXPECT_TRUE(solved.success) << solved.message;

    parameters.solver = "mumps";
    LinearSolver direct(parameters);
    EXPECT_TRUE(direct.setup(box.hessian).success);
    EXPECT_TRUE(direct.solve(x_direct, b).success);
    box.hessian.vmult(r, x);
    r -= b;
    // The identity rows of the two operators differ in scale; b and x are
    // zero there.
    EXPECT_LE(r.l2_norm(), 1.01e-10 * b.l2_norm());
    r = x;
    r -= x_direct;
    EXPECT_LE(r.l2_norm(), 1e-6 * x_direct.l2_norm());
    return solved.iterations;
  }
} // namespace

TEST(MatrixFreeMultigrid, IterationsIndependentOfTheMeshAtDegreeTwo)
{
  const unsigned int coarse = multigrid_iterations(2, 2);
  const unsigned int fine   = multigrid_iterations(2, 4);
  EXPECT_LE(fine, 1.3 * coarse + 1) << coarse << " -> " << fine;
  EXPECT_LE(coarse, 30u);
}

TEST(MatrixFreeMultigrid, MeshLevelsIterationsIndependentOfTheMesh)
{
  // 4 x 2 x 2 and 8 x 4 x 4 cells refined from 2 x 1 x 1: Q2 down one and
  // two refinements, then Q1 and ML on the coarse mesh.
  const unsigned int coarse = multigrid_iterations(2, 1, 1);
  const unsigned int fine   = multigrid_iterations(2, 1, 2);
  EXPECT_LE(fine, 1.3 * coarse + 1) << coarse << " -> " << fine;
  EXPECT_LE(coarse, 30u);
}

TEST(MatrixFreeMultigrid, ThreeLevelsAtDegreeFour)
{
  // 4 -> 2 -> 1: two polynomial transfers and a smoothed middle level.
  const unsigned int coarse = multigrid_iterations(4, 1);
  const unsigned int fine   = multigrid_iterations(4, 2);
  EXPECT_LE(fine, 1.3 * coarse + 1) << coarse << " -> " << fine;
}

// The diagonal (the Chebyshev smoothers' D) summed per point and shape
// from the cached tangent must be the assembled Hessian's on every free row
// to the round-off of the sums, for the fine level with the mass and its
// H + w M shift, projected or not, and for the Q1 level against the Q1
// matrix assembled from the same cache; constrained rows are 1.
TEST(MatrixFreeHessian, DiagonalIsTheAssembledDiagonal)
{
  // Neo-Hookean's unprojected tangent is the compact cache, the others the
  // full one.
  for (const std::string model : {"stable_neo_hookean", "neo_hookean"})
  for (const unsigned int degree : {2u, 3u})
    for (const auto projection :
         {HessianProjection::none, HessianProjection::quadrature_point})
      {
        DeformedBox box(degree, 2, model);
        box.assemble(projection);
        MatrixFreeHessian<3> matrix_free(box.potential);
        matrix_free.linearize(box.u, projection);
        const unsigned int top = matrix_free.n_levels() - 1;
        for (const unsigned int level : {0u, top})
          {
            MatrixType q1;
            if (level != top)
              matrix_free.assemble(level, q1);
            const MatrixType &reference = level == top ? box.hessian : q1;
            LevelVector diagonal;
            matrix_free.compute_diagonal(level, diagonal);
            const auto &dofs = matrix_free.dof_handler(level);
            const auto &constraints = matrix_free.constraints(level);
            double largest = 0, difference = 0;
            unsigned int k = 0;
            for (const auto i : dofs.locally_owned_dofs())
              {
                const double d = diagonal.local_element(k++);
                if (constraints.is_constrained(i))
                  {
                    EXPECT_EQ(d, 1.0) << i;
                    continue;
                  }
                largest    = std::max(largest, std::abs(reference.diag_element(i)));
                difference = std::max(difference,
                                      std::abs(reference.diag_element(i) - d));
              }
            largest    = dealii::Utilities::MPI::max(largest, MPI_COMM_WORLD);
            difference = dealii::Utilities::MPI::max(difference, MPI_COMM_WORLD);
            EXPECT_GT(largest, 0.0);
            EXPECT_LE(difference, 1e-12 * largest)
              << model << " Q" << degree << " level " << level;
          }
        // The H + w M fallback's shift is in the diagonal too.
        LevelVector plain, shifted;
        matrix_free.compute_diagonal(top, plain);
        matrix_free.set_mass_shift(1e3);
        matrix_free.compute_diagonal(top, shifted);
        double smallest_gain = std::numeric_limits<double>::max();
        for (unsigned int k = 0; k < plain.locally_owned_size(); ++k)
          if (plain.local_element(k) != 1.0)
            smallest_gain =
              std::min(smallest_gain, shifted.local_element(k) - plain.local_element(k));
        EXPECT_GT(smallest_gain, 0.0);
      }
}

// The Q1 level's matrix (ML's input), summed per point and shape pair from
// the cached tangent, must be the Q1 level operator itself: its product
// with a vector that is zero on the constraints equals the matrix-free
// product on every free row to the round-off of the sums, projected or
// not, with the mass and with the H + w M shift, under Q2 and Q3 (a Q1
// level two halvings below). A transposed block, a wrong lexicographic
// index or a shape pair counted once where it is twice is O(1).
TEST(MatrixFreeHessian, CoarseMatrixIsTheCoarseOperator)
{
  for (const std::string model : {"stable_neo_hookean", "neo_hookean"})
  for (const unsigned int degree : {2u, 3u})
    for (const auto projection :
         {HessianProjection::none, HessianProjection::quadrature_point})
      for (const double shift : {0.0, 1e3})
        {
          DeformedBox box(degree, 2, model);
          MatrixFreeHessian<3> matrix_free(box.potential);
          matrix_free.linearize(box.u, projection);
          matrix_free.set_mass_shift(shift);
          MatrixType q1;
          matrix_free.assemble(0, q1);

          const auto &dofs        = matrix_free.dof_handler(0);
          const auto &constraints = matrix_free.constraints(0);
          VectorType  v(dofs.locally_owned_dofs(), MPI_COMM_WORLD), product(v);
          for (const auto i : dofs.locally_owned_dofs())
            v[i] = constraints.is_constrained(i) ? 0.0 : std::sin(1.0 + i);
          v.compress(dealii::VectorOperation::insert);
          q1.vmult(product, v);
          LevelVector src, dst;
          matrix_free.initialize_vector(0, src);
          matrix_free.initialize_vector(0, dst);
          copy_owned(src, v);
          matrix_free.vmult(0, dst, src);

          const double difference = free_row_difference(
            dofs.locally_owned_dofs(), constraints, product, dst,
            [&](const auto i, double) {
              EXPECT_GT(q1.diag_element(i), 0.0) << i;
            });
          EXPECT_LE(difference, 1e-12)
            << model << " Q" << degree << " shift " << shift;
        }
}

namespace
{
  /** The 3-component function of @p expression (components by ';'). */
  std::unique_ptr<dealii::FunctionParser<3>>
  field(const std::string &expression)
  {
    auto f = std::make_unique<dealii::FunctionParser<3>>(3);
    f->initialize("x,y,z", expression, {});
    return f;
  }
} // namespace

// A coarser mesh's operator (a geometric multigrid level) is the Hessian
// discretized there: its tangent cached at the fine iterate interpolated
// to the coarser mesh must give w^T H v of the same box assembled on that
// mesh, to the round-off of the sums, for fields v, w that vanish on the
// clamped face. The iterate is in Q2 on both meshes (x^2, xy, xz, xyz), so
// the interpolation is exact, and w^T H v does not depend on how the two
// meshes are partitioned or numbered. The mass and clamping are in it; a
// level on the wrong displacement, density or boundary is O(1).
TEST(MatrixFreeHessian, CoarserMeshOperatorIsTheCoarserDiscretization)
{
  for (const auto projection :
       {HessianProjection::none, HessianProjection::quadrature_point})
    {
      DeformedBox fine(2, 1, "stable_neo_hookean", true, 2);
      DeformedBox coarse(2, 1, "stable_neo_hookean", true, 1);
      MatrixFreeHessian<3> fine_operator(fine.potential);
      fine_operator.linearize(fine.u, projection);
      const auto meshes = dealii::MGTransferGlobalCoarseningTools::
        create_geometric_coarsening_sequence(fine.disc.triangulation);
      ASSERT_EQ(meshes.size(), 3u);
      MatrixFreeHessian<3> level(fine_operator, meshes[1], false);
      ASSERT_EQ(level.n_levels(), 1u);

      const unsigned int top = fine_operator.n_levels() - 1;
      dealii::MGTwoLevelTransfer<3, LevelVector> transfer;
      transfer.reinit(fine_operator.dof_handler(top), level.dof_handler(0),
                      fine_operator.constraints(top), level.constraints(0));
      LevelVector fine_u, u;
      fine_operator.initialize_vector(top, fine_u);
      level.initialize_vector(0, u);
      copy_owned(fine_u, fine.u);
      transfer.interpolate(u, fine_u);
      level.linearize_level(u, projection);

      const std::string v_field = "x*sin(1+y+2*z); x*x*cos(y); x*(y-z*z)",
                        w_field = "x*(1+y*z); x*cos(2*z+y); x*x*(1-y)";
      LevelVector v, w, product;
      for (auto *vector : {&v, &w, &product})
        level.initialize_vector(0, *vector);
      const dealii::MappingQ<3> mapping(1);
      dealii::VectorTools::interpolate(mapping, level.dof_handler(0),
                                       *field(v_field), v);
      dealii::VectorTools::interpolate(mapping, level.dof_handler(0),
                                       *field(w_field), w);
      level.vmult(0, product, v);
      const double on_level = w * product;

      coarse.assemble(projection);
      VectorType cv, cw, cproduct;
      for (auto *vector : {&cv, &cw, &cproduct})
        coarse.disc.reinit_vector(*vector);
      coarse.disc.interpolate(v_field, cv);
      coarse.disc.interpolate(w_field, cw);
      coarse.hessian.vmult(cproduct, cv);
      const double assembled = cw * cproduct;
      EXPECT_GT(std::abs(assembled), 0.0);
      EXPECT_LE(std::abs(on_level - assembled), 1e-12 * std::abs(assembled))
        << on_level << " against " << assembled;
    }
}
