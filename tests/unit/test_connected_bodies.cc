// The bodies of a mesh (fem/connected_bodies.h) and their rigid-body modes
// (fem/rigid_body_modes.h), on two boxes that do not touch and on one.
//
// Bodies: two boxes are two bodies and one box is one, on hexahedra
// (p4est) and tetrahedra (fully distributed, no replicated coarse mesh);
// every dof carries the body of the box its support point is in, the
// first box of the mesh file is body 0, and each body's bounding box is
// its box, on any number of ranks (unit_contact_surface_np2 runs these on
// two; on three by hand).
//
// Modes: each one is in the kernel of the unconstrained elastic Hessian
// at rest (the linear elasticity operator), is its body's translation or
// rotation about its box's centre and zero off its body; one body gives
// bit for bit the modes
// of the former single-body code; the modes of the Q1 level of a p-
// multigrid interpolate the Q2 ones (same bodies, order and centres);
// CG with ML AMG on the per-body near-null space converges.

#include <vbe/energy/elastic_term.h>
#include <vbe/energy/incremental_potential.h>
#include <vbe/energy/inertia_term.h>
#include <vbe/fem/connected_bodies.h>
#include <vbe/fem/discretization.h>
#include <vbe/fem/linear_coarse_level.h>
#include <vbe/fem/rigid_body_modes.h>
#include <vbe/material/material_registry.h>
#include <vbe/solvers/linear/linear_solver.h>

#include <deal.II/base/mpi.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_out.h>
#include <deal.II/grid/grid_tools.h>

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>

namespace
{
  using namespace vbe;

  // Box 0 and box 1, apart (x < 1.25 is box 0): corners in 3D, the first
  // dim coordinates in 2D. Box 0's centre (0.5, 0.25, 0.3) is also what the
  // former code's average of equal centres over 1, 2 or 3 ranks gives.
  constexpr double       box_corners[2][2][3] = {{{0, 0, 0}, {1, 0.5, 0.6}},
                                                 {{1.5, -0.2, 0.1}, {2.3, 0.6, 0.5}}};
  constexpr unsigned int box_cells[2][3]      = {{3, 2, 2}, {2, 2, 1}};

  template <int dim>
  dealii::Point<dim>
  corner(const unsigned int box, const unsigned int which)
  {
    dealii::Point<dim> p;
    for (unsigned int d = 0; d < dim; ++d)
      p[d] = box_corners[box][which][d];
    return p;
  }

  template <int dim>
  dealii::BoundingBox<dim>
  box_of(const unsigned int box)
  {
    return dealii::BoundingBox<dim>(
        std::make_pair(corner<dim>(box, 0), corner<dim>(box, 1)));
  }

  template <int dim>
  void
  make_boxes(const unsigned int          n_boxes,
             const bool                  simplex,
             dealii::Triangulation<dim> &boxes)
  {
    std::vector<dealii::Triangulation<dim>> each(n_boxes);
    for (unsigned int b = 0; b < n_boxes; ++b)
      dealii::GridGenerator::subdivided_hyper_rectangle(
          each[b],
          std::vector<unsigned int>(box_cells[b], box_cells[b] + dim),
          corner<dim>(b, 0),
          corner<dim>(b, 1));
    dealii::Triangulation<dim> hypercubes;
    if (n_boxes == 1)
      hypercubes.copy_triangulation(each[0]);
    else
      dealii::GridGenerator::merge_triangulations(each[0], each[1], hypercubes);
    if (simplex)
      dealii::GridGenerator::convert_hypercube_to_simplex_mesh(hypercubes,
                                                               boxes);
    else
      boxes.copy_triangulation(hypercubes);
  }

  /**
   * The boxes as the Discretization of a gmsh file (the way a scene reads
   * a mesh of several bodies), all faces of boundary id 0, none clamped.
   * Each rank writes and reads its own copy of the file, removed once read.
   */
  template <int dim>
  std::unique_ptr<Discretization<dim>>
  discretize_boxes(const unsigned int n_boxes,
                   const bool         simplex,
                   const unsigned int degree,
                   const unsigned int refinements = 0)
  {
    dealii::Triangulation<dim> boxes;
    make_boxes(n_boxes, simplex, boxes);
    const auto path =
        std::filesystem::temp_directory_path() /
        ("vbe_connected_bodies_" + std::to_string(::getpid()) + ".msh");
    {
      std::ofstream out(path);
      dealii::GridOut().write_msh(boxes, out);
    }
    DiscretizationSettings settings;
    settings.file                     = "unit-test";
    settings.dimension                = dim;
    settings.mesh.source              = "file";
    settings.mesh.file                = path.string();
    settings.discretization.fe_degree = degree;
    settings.mesh.global_refinements  = refinements;
    auto disc = std::make_unique<Discretization<dim>>(settings, MPI_COMM_WORLD);
    std::filesystem::remove(path);
    return disc;
  }

  /** Elastic Hessian at rest, no constraints: linear elasticity. */
  template <int dim>
  MatrixType
  elastic_hessian(const Discretization<dim> &disc, const bool with_inertia)
  {
    std::map<dealii::types::material_id, std::shared_ptr<const Material<dim>>>
        models;
    models[0] = create_material<dim>("neo_hookean", ElasticConstants{});
    IncrementalPotential<dim> potential(disc);
    potential.add_term(std::make_shared<ElasticTerm<dim>>(models));
    VectorType u, g;
    disc.reinit_vector(u);
    disc.reinit_vector(g);
    if (with_inertia)
      {
        auto inertia = std::make_shared<InertiaTerm<dim>>(
            disc,
            std::map<dealii::types::material_id, double>{{0, 1000.0}},
            false);
        inertia->set_step(0.01, u);
        potential.add_term(inertia);
      }
    MatrixType hessian;
    disc.reinit_matrix(hessian);
    potential.evaluate(u, EvaluationLevel::hessian, &g, &hessian);
    return hessian;
  }

  template <int dim>
  std::map<dealii::types::global_dof_index, dealii::Point<dim>>
  support_points(const Discretization<dim> &disc)
  {
    std::map<dealii::types::global_dof_index, dealii::Point<dim>> points;
    dealii::DoFTools::map_dofs_to_support_points(
        disc.mapping, disc.dof_handler, points);
    return points;
  }

  template <int dim>
  void
  check_bodies(const unsigned int n_boxes,
               const bool         simplex,
               const unsigned int degree,
               const unsigned int refinements)
  {
    SCOPED_TRACE(std::to_string(dim) + "D, " + std::to_string(n_boxes) +
                 " boxes, " + (simplex ? "P" : "Q") + std::to_string(degree) +
                 ", refined " + std::to_string(refinements));
    const auto disc =
        discretize_boxes<dim>(n_boxes, simplex, degree, refinements);
    ASSERT_EQ(disc->is_simplex(), simplex);
    const auto bodies = find_connected_bodies(disc->dof_handler);
    ASSERT_EQ(bodies.n_bodies, n_boxes);
    ASSERT_EQ(bodies.bounding_boxes.size(), n_boxes);
    for (unsigned int b = 0; b < n_boxes; ++b)
      for (unsigned int d = 0; d < dim; ++d)
        {
          EXPECT_EQ(bodies.bounding_boxes[b].lower_bound(d),
                    box_corners[b][0][d]);
          EXPECT_EQ(bodies.bounding_boxes[b].upper_bound(d),
                    box_corners[b][1][d]);
        }
    unsigned int wrong = 0;
    for (const auto &[dof, X] : support_points(*disc))
      if (disc->owned_dofs.is_element(dof))
        wrong += bodies.body_of(dof) != (X[0] < 1.25 ? 0u : 1u);
    EXPECT_EQ(dealii::Utilities::MPI::sum(wrong, MPI_COMM_WORLD), 0u);
  }
} // namespace

TEST(ConnectedBodies, CountsTheBoxesAndNumbersThemByTheirCells)
{
  for (const bool simplex : {false, true})
    for (const unsigned int degree : {1u, 2u})
      for (const unsigned int n_boxes : {1u, 2u})
        {
          // Refined, a body crosses more ranks: more rounds of exchange.
          const unsigned int refinements = degree == 1 ? 1 : 0;
          check_bodies<2>(n_boxes, simplex, degree, refinements + 1);
          check_bodies<3>(n_boxes, simplex, degree, refinements);
        }
}

namespace
{
  /** Component of every locally owned dof. */
  template <int dim>
  std::map<dealii::types::global_dof_index, unsigned int>
  owned_components(const Discretization<dim> &disc)
  {
    std::map<dealii::types::global_dof_index, unsigned int> component;
    std::vector<dealii::types::global_dof_index>            indices(
        disc.fe.n_dofs_per_cell());
    for (const auto &cell : disc.dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          cell->get_dof_indices(indices);
          for (unsigned int i = 0; i < indices.size(); ++i)
            if (disc.owned_dofs.is_element(indices[i]))
              component[indices[i]] = disc.dof_component[i];
        }
    return component;
  }

  /**
   * Entry @p k of the rigid motions of box @p box at @p X, component @p c:
   * translations e_k, then rotations about the box's centre C with the
   * former code's signs: 2D e_z x (X - C), 3D (X - C) x e_r for r = x, y, z.
   */
  template <int dim>
  double
  rigid_motion(const unsigned int        k,
               const unsigned int        box,
               const dealii::Point<dim> &X,
               const unsigned int        c)
  {
    if (k < dim)
      return k == c ? 1.0 : 0.0;
    const auto Y = X - box_of<dim>(box).center();
    if (dim == 2)
      return c == 0 ? -Y[1] : Y[0];
    const unsigned int r = k - dim;
    if (c == (r + 1) % 3)
      return Y[(r + 2) % 3];
    if (c == (r + 2) % 3)
      return -Y[(r + 1) % 3];
    return 0.0;
  }

  template <int dim>
  void
  check_modes(const unsigned int n_boxes,
              const bool         simplex,
              const unsigned int degree)
  {
    SCOPED_TRACE(std::to_string(dim) + "D, " + std::to_string(n_boxes) +
                 " boxes, " + (simplex ? "P" : "Q") + std::to_string(degree));
    const auto         disc  = discretize_boxes<dim>(n_boxes, simplex, degree);
    const auto         modes = disc->rigid_body_modes();
    const auto         hessian  = elastic_hessian(*disc, false);
    const unsigned int per_body = dim == 2 ? 3 : 6;
    ASSERT_EQ(modes.size(), n_boxes * per_body);

    const auto points    = support_points(*disc);
    const auto component = owned_components(*disc);
    VectorType Hm, Hx;
    disc->reinit_vector(Hm);
    disc->reinit_vector(Hx);
    for (unsigned int k = 0; k < modes.size(); ++k)
      {
        const unsigned int body = k / per_body;
        // In the kernel: H m is round-off next to H x for an x of the
        // same size and support that is no rigid motion.
        VectorType x = modes[k];
        for (const auto dof : disc->owned_dofs)
          x[dof] *= std::sin(1.0 + dof);
        x *= modes[k].l2_norm() / x.l2_norm();
        hessian.vmult(Hm, modes[k]);
        hessian.vmult(Hx, x);
        EXPECT_LT(Hm.l2_norm(), 1e-12 * Hx.l2_norm()) << "mode " << k;
        // Body b's motion on its dofs (box b: x below 1.25 or not), zero
        // on the other bodies'.
        unsigned int wrong = 0;
        for (const auto &[dof, c] : component)
          {
            const auto  &X = points.at(dof);
            const double expected =
                (X[0] < 1.25 ? 0u : 1u) == body
                    ? rigid_motion<dim>(k % per_body, body, X, c)
                    : 0.0;
            wrong += modes[k][dof] != expected;
          }
        EXPECT_EQ(dealii::Utilities::MPI::sum(wrong, MPI_COMM_WORLD), 0u)
            << "mode " << k << " is not the motion of body " << body;
      }
  }
} // namespace

TEST(ConnectedBodies, EachBodysModesAreInTheKernelAndOnItsBodyOnly)
{
  for (const bool simplex : {false, true})
    for (const unsigned int degree : {1u, 2u})
      for (const unsigned int n_boxes : {1u, 2u})
        {
          check_modes<2>(n_boxes, simplex, degree);
          check_modes<3>(n_boxes, simplex, degree);
        }
}

namespace
{
  /**
   * The former single-body modes: translations and rotations about
   * @p centre on every dof, from the same support points and components.
   */
  template <int dim>
  std::vector<VectorType>
  former_modes(const Discretization<dim> &disc,
               const dealii::Point<dim>  &centre)
  {
    const auto points = support_points(disc);
    std::map<dealii::types::global_dof_index, unsigned int> component_of;
    std::vector<dealii::types::global_dof_index>            indices(
        disc.fe.n_dofs_per_cell());
    for (const auto &cell : disc.dof_handler.active_cell_iterators())
      if (cell->is_locally_owned())
        {
          cell->get_dof_indices(indices);
          for (unsigned int i = 0; i < indices.size(); ++i)
            component_of[indices[i]] = disc.dof_component[i];
        }
    std::vector<VectorType> modes(dim == 2 ? 3 : 6);
    for (auto &m : modes)
      disc.reinit_vector(m);
    for (const auto &[dof, point] : points)
      if (disc.owned_dofs.is_element(dof))
        {
          const unsigned int c = component_of.at(dof);
          const auto         X = point - centre;
          modes[c][dof]        = 1.0;
          if (dim == 2)
            modes[2][dof] = c == 0 ? -X[1] : X[0];
          else
            {
              const unsigned int a = (c + 1) % 3, b = (c + 2) % 3;
              modes[dim + a][dof] = -X[b];
              modes[dim + b][dof] = X[a];
            }
        }
    for (auto &m : modes)
      m.compress(dealii::VectorOperation::insert);
    return modes;
  }

  template <int dim>
  void
  check_one_body_modes(const bool simplex, const unsigned int degree)
  {
    SCOPED_TRACE(std::to_string(dim) + "D, " + (simplex ? "P" : "Q") +
                 std::to_string(degree));
    const auto     disc = discretize_boxes<dim>(1, simplex, degree);
    const MPI_Comm comm = MPI_COMM_WORLD;
    // The former centre: each rank's box of its (non-artificial and, on
    // p4est, artificial) cells, averaged over the ranks. On p4est every
    // rank's box is the whole mesh's; a fully distributed rank sees only
    // its own and its ghost cells, so there it was rank dependent and the
    // box of the whole mesh is what it stood for.
    dealii::Point<dim> centre =
        dealii::GridTools::compute_bounding_box(disc->triangulation).center();
    for (unsigned int d = 0; d < dim; ++d)
      centre[d] = dealii::Utilities::MPI::sum(centre[d], comm) /
                  dealii::Utilities::MPI::n_mpi_processes(comm);
    if (simplex && dealii::Utilities::MPI::n_mpi_processes(comm) > 1)
      centre = box_of<dim>(0).center();
    EXPECT_EQ(centre, box_of<dim>(0).center());
    const auto expected = former_modes(*disc, centre);
    const auto modes    = disc->rigid_body_modes();
    ASSERT_EQ(modes.size(), expected.size());
    for (unsigned int k = 0; k < modes.size(); ++k)
      {
        VectorType difference = modes[k];
        difference -= expected[k];
        EXPECT_EQ(difference.linfty_norm(), 0.0) << "mode " << k;
      }
  }
} // namespace

TEST(ConnectedBodies, OneBodyGivesTheFormerModesBitForBit)
{
  for (const bool simplex : {false, true})
    for (const unsigned int degree : {1u, 2u})
      {
        check_one_body_modes<2>(simplex, degree);
        check_one_body_modes<3>(simplex, degree);
      }
}

TEST(ConnectedBodies, LinearLevelModesInterpolateTheFineOnes)
{
  for (const bool simplex : {false, true})
    {
      SCOPED_TRACE(simplex ? "P2" : "Q2");
      const auto disc  = discretize_boxes<3>(2, simplex, 2);
      const auto level = make_linear_coarse_level(*disc);
      const auto fine  = disc->rigid_body_modes();
      ASSERT_EQ(level->rigid_body_modes.size(), fine.size());
      VectorType interpolated;
      disc->reinit_vector(interpolated);
      for (unsigned int k = 0; k < fine.size(); ++k)
        {
          level->prolongation.vmult(interpolated, level->rigid_body_modes[k]);
          interpolated -= fine[k];
          EXPECT_LT(interpolated.linfty_norm(), 1e-14 * fine[k].linfty_norm())
              << "mode " << k;
        }
    }
}

namespace
{
  // CG iterations with ML AMG on @p modes, to a relative residual of 1e-8.
  unsigned int
  amg_iterations(const MatrixType              &hessian,
                 const Discretization<3>       &disc,
                 const std::vector<VectorType> &modes)
  {
    VectorType b, x, r;
    for (VectorType *v : {&b, &x, &r})
      disc.reinit_vector(*v);
    for (const auto i : disc.owned_dofs)
      b[i] = std::sin(1.0 + i);
    b.compress(dealii::VectorOperation::insert);
    LinearSolverParameters parameters;
    parameters.solver             = "cg";
    parameters.preconditioner     = "amg";
    parameters.relative_tolerance = 1e-8;
    LinearSolver amg(parameters, MultigridData{modes, nullptr});
    EXPECT_TRUE(amg.setup(hessian).success);
    const LinearSolveReport solved = amg.solve(x, b);
    EXPECT_TRUE(solved.success) << solved.message;
    hessian.vmult(r, x);
    r -= b;
    EXPECT_LE(r.l2_norm(), 1.01e-8 * b.l2_norm());
    return solved.iterations;
  }
} // namespace

TEST(ConnectedBodies, AmgConvergesOnEachBodysModes)
{
  const auto         disc    = discretize_boxes<3>(2, false, 1, 2);
  const auto         hessian = elastic_hessian(*disc, true);
  const unsigned int per_body =
      amg_iterations(hessian, *disc, disc->rigid_body_modes());
  // The former modes about the centre of both boxes, for comparison.
  dealii::BoundingBox<3> both = box_of<3>(0);
  both.merge_with(box_of<3>(1));
  const unsigned int global =
      amg_iterations(hessian, *disc, former_modes(*disc, both.center()));
  EXPECT_LE(per_body, global + 2) << per_body << " vs " << global;
  if (dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
    std::cout << "CG+AMG iterations: per-body modes " << per_body
              << ", one set about the centre of both " << global << std::endl;
}
