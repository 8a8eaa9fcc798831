// Mesh/Bodies: several generated bodies in one coarse mesh. Two shifted
// boxes give the sum of their cells, each its material id, each face the
// boundary id its own box gave it (merge_triangulations drops them), the
// shifted bounding boxes, also split into simplices and as a
// Discretization; one body without shift is the Generator's mesh; curved
// bodies refine onto their moved surfaces (flat() onto their coarse
// faces); every bad body is an InputError naming Mesh/Bodies and the body.

#include <vbe/base/input_error.h>
#include <vbe/experiment/scene.h>
#include <vbe/fem/discretization.h>
#include <vbe/fem/mesh_factory.h>
#include <vbe/fem/mesh_parameters.h>

#include <deal.II/base/mpi.h>
#include <deal.II/grid/grid_tools.h>

#include "box_scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <map>
#include <set>

namespace
{
  using namespace vbe;

  // Mesh/Bodies (and more Mesh entries) parsed as a scene file would be.
  MeshParameters
  parse_mesh(const std::string &entries, const unsigned int dim = 3)
  {
    dealii::ParameterHandler prm;
    MeshParameters::declare_parameters(prm, dim);
    prm.parse_input_from_string("subsection Mesh\n" + entries + "\nend\n");
    MeshParameters mesh;
    mesh.parse_parameters(prm, ParseContext{"unit-test", dim});
    return mesh;
  }

  DiscretizationSettings
  settings_of(const MeshParameters &mesh, const unsigned int dim = 3)
  {
    DiscretizationSettings s;
    s.file                 = "unit-test";
    s.dimension            = dim;
    s.mesh                 = mesh;
    s.defined_material_ids = {0, 1, 2};
    return s;
  }

  // Runs @p make, which must throw an InputError holding every word.
  void
  expect_input_error(const std::function<void()>    &make,
                     const std::vector<std::string> &words)
  {
    try
      {
        make();
        ADD_FAILURE() << "no InputError; expected one with '" << words[0]
                      << "'";
      }
    catch (const InputError &e)
      {
        const std::string message = e.what();
        for (const auto &w : words)
          EXPECT_NE(message.find(w), std::string::npos)
            << "'" << w << "' is not in: " << message;
      }
  }

  // A 2 x 1 x 1 box [0,1]x[0,0.5]x[0,0.4] of material 1 and a 1 x 2 x 1
  // box of the same size, of material 2, shifted by (2, 1, -1).
  const std::string two_boxes =
    "set Bodies = subdivided_hyper_rectangle(2, 1, 1 : 0, 0, 0 : 1, 0.5, "
    "0.4 : true) material(1); subdivided_hyper_rectangle(1, 2, 1 : 0, 0, 0 "
    ": 1, 0.5, 0.4 : true) shift(2, 1, -1) material(2)";
  const double box_upper[3] = {1.0, 0.5, 0.4};
  const double box_shift[3][3] = {{0, 0, 0}, {0, 0, 0}, {2, 1, -1}};

  // The id colorize gives the face of centre @p c of the box shifted by
  // @p shift: 2d on its lower side in direction d, 2d + 1 on its upper.
  int
  colorized_id(const dealii::Point<3> &c, const double *shift)
  {
    for (unsigned int d = 0; d < 3; ++d)
      {
        if (std::abs(c[d] - shift[d]) < 1e-12)
          return 2 * d;
        if (std::abs(c[d] - shift[d] - box_upper[d]) < 1e-12)
          return 2 * d + 1;
      }
    return -1;
  }

  // Checks the two boxes' merged mesh: each cell's material, each
  // boundary face's id, each body's bounding box.
  void
  check_two_boxes(const dealii::Triangulation<3> &tria,
                  const unsigned int              cells_per_hex)
  {
    EXPECT_EQ(tria.n_active_cells(), (2u + 2u) * cells_per_hex);
    std::map<unsigned int, dealii::BoundingBox<3>> boxes;
    std::map<unsigned int, unsigned int>           cells;
    std::set<int>                                  seen_ids[3];
    for (const auto &cell : tria.active_cell_iterators())
      {
        const unsigned int m = cell->material_id();
        ASSERT_TRUE(m == 1 || m == 2) << "material id " << m;
        ++cells[m];
        EXPECT_EQ(cell->center()[0] < 1.5, m == 1) << "cell of body " << m;
        for (const unsigned int v : cell->vertex_indices())
          {
            const dealii::BoundingBox<3> point(
              std::make_pair(cell->vertex(v), cell->vertex(v)));
            if (boxes.count(m) == 0)
              boxes.emplace(m, point);
            else
              boxes.at(m).merge_with(point);
          }
        for (const auto &face : cell->face_iterators())
          if (face->at_boundary())
            {
              const int expected = colorized_id(face->center(), box_shift[m]);
              EXPECT_EQ(static_cast<int>(face->boundary_id()), expected)
                << "face at " << face->center() << " of body " << m;
              seen_ids[m].insert(face->boundary_id());
            }
      }
    EXPECT_EQ(cells[1], 2 * cells_per_hex);
    EXPECT_EQ(cells[2], 2 * cells_per_hex);
    for (const unsigned int m : {1u, 2u})
      {
        EXPECT_EQ(seen_ids[m], (std::set<int>{0, 1, 2, 3, 4, 5}));
        const auto corners = boxes.at(m).get_boundary_points();
        for (unsigned int d = 0; d < 3; ++d)
          {
            EXPECT_NEAR(corners.first[d], box_shift[m][d], 1e-14);
            EXPECT_NEAR(corners.second[d], box_shift[m][d] + box_upper[d],
                        1e-14);
          }
      }
  }
} // namespace

TEST(MeshBodies, TwoShiftedBoxesKeepTheirIds)
{
  const auto mesh = parse_mesh(two_boxes);
  ASSERT_EQ(mesh.bodies.size(), 2u);
  EXPECT_EQ(mesh.bodies[1].generator_name, "subdivided_hyper_rectangle");
  EXPECT_EQ(mesh.bodies[1].generator_arguments,
            "1, 2, 1 : 0, 0, 0 : 1, 0.5, 0.4 : true");
  EXPECT_EQ(mesh.bodies[1].shift, (std::vector<double>{2, 1, -1}));
  EXPECT_EQ(mesh.bodies[1].material_id, 2u);
  EXPECT_TRUE(mesh.bodies[0].shift.empty());

  dealii::Triangulation<3> tria;
  create_coarse_mesh(settings_of(mesh), tria);
  check_two_boxes(tria, 1);
}

TEST(MeshBodies, RotatedBeforeShifted)
{
  // The unit box turned by 90 degrees about z maps (x, y) to (-y, x), so
  // it fills [-1, 0] x [0, 1] before its shift by (3, 0, 0); 2D likewise.
  const auto mesh = parse_mesh(
    "set Bodies = subdivided_hyper_rectangle(1, 1, 1 : 0, 0, 0 : 1, 1, 1 : "
    "true); subdivided_hyper_rectangle(1, 1, 1 : 0, 0, 0 : 1, 1, 1 : true) "
    "shift(3, 0, 0) rotate(90, 0, 0, 2)");
  EXPECT_EQ(mesh.bodies[1].rotation, (std::vector<double>{90, 0, 0, 2}));
  dealii::Triangulation<3> tria;
  create_coarse_mesh(settings_of(mesh), tria);
  ASSERT_EQ(tria.n_active_cells(), 2u);
  const auto corners = dealii::GridTools::compute_bounding_box(tria)
                         .get_boundary_points();
  EXPECT_NEAR(corners.first[0], 0.0, 1e-14);
  EXPECT_NEAR(corners.second[0], 3.0, 1e-14);
  for (const auto &cell : tria.active_cell_iterators())
    if (cell->center()[0] > 1.5)
      for (const unsigned int v : cell->vertex_indices())
        {
          EXPECT_NEAR(cell->vertex(v)[0], cell->vertex(v)[0] < 2.5 ? 2.0 : 3.0,
                      1e-14);
          EXPECT_GT(cell->vertex(v)[1], -1e-14);
          EXPECT_LT(cell->vertex(v)[1], 1.0 + 1e-14);
        }
  const auto plane = parse_mesh(
    "set Bodies = hyper_cube(0 : 1 : false) rotate(-90) shift(0, 3)", 2);
  dealii::Triangulation<2> square;
  create_coarse_mesh(settings_of(plane, 2), square);
  const auto box = dealii::GridTools::compute_bounding_box(square)
                     .get_boundary_points();
  // (x, y) -> (y, -x), then up by 3: [0, 1] x [2, 3].
  EXPECT_NEAR(box.first[0], 0.0, 1e-14);
  EXPECT_NEAR(box.first[1], 2.0, 1e-14);
  EXPECT_NEAR(box.second[1], 3.0, 1e-14);
}

TEST(MeshBodies, SimplexCellsSplitTheMergedMesh)
{
  const auto mesh = parse_mesh(two_boxes + "\nset Cell type = simplex");
  dealii::Triangulation<3> tria;
  create_coarse_mesh(settings_of(mesh), tria);
  EXPECT_TRUE(tria.all_reference_cells_are_simplex());
  check_two_boxes(tria, 24);
}

TEST(MeshBodies, TwoBallsIn2dAndADiscretization)
{
  // The example of the entry's documentation, in 2D: 5 cells a ball.
  for (const std::string flat : {"", " flat()"})
    {
      const auto mesh = parse_mesh(
        "set Bodies = hyper_ball(0, 0 : 0.5 : false) shift(-0.6, 0) "
        "material(1)" + flat + "; hyper_ball(0, 0 : 0.5 : false) shift(0.6, "
        "0) material(2)" + flat + "\nset Global refinements = 1",
        2);
      Scene s = vbe_test::neo_hookean_box(2, 1, "1, 1 : 0, 0 : 1, 1 : false");
      s.mesh                 = mesh;
      s.boundary.clamped_ids = {0};
      s.materials[0].id      = 1;
      s.materials.push_back(s.materials[0]);
      s.materials[1].id = 2;
      const Discretization<2> disc(discretization_settings(s), MPI_COMM_WORLD);
      EXPECT_EQ(disc.triangulation.n_global_active_cells(), 2u * 5u * 4u);
      // The coarse ball's outer vertices lie on its diagonals; refinement
      // puts the new ones on the circle (its manifold, shifted with the
      // ball), or with flat() halfway between them.
      const double reach = 0.6 + (flat.empty() ? 0.5 : 0.5 / std::sqrt(2.0));
      const auto   box =
        dealii::GridTools::compute_bounding_box(disc.triangulation);
      EXPECT_NEAR(box.get_boundary_points().first[0], -reach, 1e-12) << flat;
      EXPECT_NEAR(box.get_boundary_points().second[0], reach, 1e-12) << flat;
    }
}

namespace
{
  // The rotation by @p degrees about @p axis (Rodrigues' formula, written
  // out here so that the test does not share the code's rotation).
  dealii::Tensor<2, 3>
  rodrigues(const double degrees, dealii::Tensor<1, 3> axis)
  {
    axis /= axis.norm();
    const double         a = degrees * dealii::numbers::PI / 180;
    dealii::Tensor<2, 3> r;
    for (unsigned int i = 0; i < 3; ++i)
      for (unsigned int j = 0; j < 3; ++j)
        r[i][j] = std::cos(a) * (i == j) + (1 - std::cos(a)) * axis[i] * axis[j];
    r[0][1] -= std::sin(a) * axis[2];
    r[1][0] += std::sin(a) * axis[2];
    r[0][2] += std::sin(a) * axis[1];
    r[2][0] -= std::sin(a) * axis[1];
    r[1][2] -= std::sin(a) * axis[0];
    r[2][1] += std::sin(a) * axis[0];
    return r;
  }

  // The largest |distance(v)| over boundary vertices v of cells that
  // @p mine selects.
  template <typename Distance, typename Mine>
  double
  farthest_boundary_vertex(const dealii::Triangulation<3> &tria,
                           const Distance                 &distance,
                           const Mine                     &mine)
  {
    double farthest = 0;
    for (const auto &cell : tria.active_cell_iterators())
      if (mine(cell->center()))
        for (const auto &face : cell->face_iterators())
          if (face->at_boundary())
            for (const unsigned int v : face->vertex_indices())
              farthest = std::max(farthest, std::abs(distance(face->vertex(v))));
    return farthest;
  }
} // namespace

TEST(MeshBodies, CurvedBodiesRefineOntoTheirMovedSurfaces)
{
  // A ball turned about a skew axis and shifted, and a cylinder (axis x,
  // radius 0.1, half length 0.2) turned by 40 degrees about (1, 1, 0) and
  // shifted: after two refinements every boundary vertex lies on the moved
  // sphere, or on the moved cylinder's hull or caps, to round-off. With
  // flat() the ball's refined vertices lie inside the sphere.
  const dealii::Point<3>     ball_centre(0.5, 0, 0);
  const dealii::Tensor<1, 3> cylinder_shift({-0.5, 0.1, 0});
  const dealii::Tensor<1, 3> axis =
    rodrigues(40, dealii::Tensor<1, 3>({1, 1, 0})) *
    dealii::Tensor<1, 3>({1, 0, 0});
  const auto ball_distance = [&](const dealii::Point<3> &p) {
    return p.distance(ball_centre) - 0.1;
  };
  const auto cylinder_distance = [&](const dealii::Point<3> &p) {
    const dealii::Tensor<1, 3> q      = p - dealii::Point<3>(cylinder_shift);
    const double               along  = q * axis;
    const double               radial = (q - along * axis).norm();
    return std::min(std::abs(radial - 0.1), std::abs(std::abs(along) - 0.2));
  };
  for (const std::string flat : {"", " flat()"})
    {
      const auto mesh = parse_mesh(
        "set Bodies = hyper_ball(0, 0, 0 : 0.1 : false) rotate(30, 1, 2, 3) "
        "shift(0.5, 0, 0)" + flat + "; cylinder(0.1 : 0.2) rotate(40, 1, 1, "
        "0) shift(-0.5, 0.1, 0)");
      dealii::Triangulation<3> tria;
      create_coarse_mesh(settings_of(mesh), tria);
      tria.refine_global(2);
      const auto in_ball = [](const dealii::Point<3> &c) { return c[0] > 0; };
      const auto in_cylinder = [](const dealii::Point<3> &c) {
        return c[0] < 0;
      };
      const double off_sphere =
        farthest_boundary_vertex(tria, ball_distance, in_ball);
      if (flat.empty())
        EXPECT_LT(off_sphere, 1e-12);
      else
        EXPECT_GT(off_sphere, 0.1 * 0.05); // the coarse faces are planes
      EXPECT_LT(farthest_boundary_vertex(tria, cylinder_distance, in_cylinder),
                1e-12)
        << flat;
    }
}

TEST(MeshBodies, OneCurvedBodyIsTheGeneratorsMesh)
{
  // Unmoved, a body's manifolds are the generator's: refinement puts every
  // vertex where it puts the Generator's, to the bit.
  const std::string        ball = "0, 0, 0 : 0.1 : false";
  dealii::Triangulation<3> from_generator, from_body;
  create_coarse_mesh(settings_of(parse_mesh("set Generator = hyper_ball\n"
                                            "set Generator arguments = " +
                                            ball)),
                     from_generator);
  create_coarse_mesh(settings_of(parse_mesh("set Bodies = hyper_ball(" +
                                            ball + ")")),
                     from_body);
  from_generator.refine_global(2);
  from_body.refine_global(2);
  std::set<std::vector<double>> generator_vertices, body_vertices;
  for (const auto &v : from_generator.get_vertices())
    generator_vertices.insert({v[0], v[1], v[2]});
  for (const auto &v : from_body.get_vertices())
    body_vertices.insert({v[0], v[1], v[2]});
  EXPECT_EQ(body_vertices.size(), from_body.n_vertices());
  EXPECT_EQ(body_vertices, generator_vertices);
}

TEST(MeshBodies, OneBodyIsTheGeneratorsMesh)
{
  const std::string arguments = "3, 2, 1 : 0, 0, 0 : 1, 0.5, 0.4 : true";
  dealii::Triangulation<3> from_generator, from_body;
  create_coarse_mesh(
    settings_of(parse_mesh("set Generator arguments = " + arguments)),
    from_generator);
  create_coarse_mesh(settings_of(parse_mesh(
                       "set Bodies = subdivided_hyper_rectangle(" +
                       arguments + ")")),
                     from_body);
  ASSERT_EQ(from_body.n_active_cells(), from_generator.n_active_cells());
  std::map<std::vector<double>, int> faces;
  const auto key = [](const auto &face) {
    const auto c = face->center(); // to 1e-9: the merge may reorder
    return std::vector<double>{std::round(c[0] * 1e9),
                               std::round(c[1] * 1e9),
                               std::round(c[2] * 1e9)};
  };
  for (const auto &cell : from_generator.active_cell_iterators())
    for (const auto &face : cell->face_iterators())
      if (face->at_boundary())
        faces[key(face)] = face->boundary_id();
  unsigned int matched = 0;
  for (const auto &cell : from_body.active_cell_iterators())
    {
      EXPECT_EQ(cell->material_id(), 0u);
      for (const auto &face : cell->face_iterators())
        if (face->at_boundary())
          {
            const auto found = faces.find(key(face));
            ASSERT_NE(found, faces.end()) << face->center();
            EXPECT_EQ(static_cast<int>(face->boundary_id()), found->second);
            ++matched;
          }
    }
  EXPECT_EQ(matched, faces.size());
}

TEST(MeshBodies, BadBodiesNameTheEntryAndTheBody)
{
  const std::string box = "subdivided_hyper_rectangle(1, 1, 1 : 0, 0, 0 : "
                          "1, 1, 1 : true)";
  const auto mesh_of = [&](const std::string &bodies) {
    return [=]() {
      dealii::Triangulation<3> tria;
      create_coarse_mesh(settings_of(parse_mesh("set Bodies = " + bodies)),
                         tria);
    };
  };
  // Errors of the syntax, found while parsing.
  expect_input_error(mesh_of(box + "; " + box + " shift(2, 0)"),
                     {"Mesh/Bodies", "body 2", "shift(2, 0)",
                      "not 3 numbers"});
  expect_input_error(mesh_of(box + " shift(2, 0, x)"),
                     {"Mesh/Bodies", "body 1", "not 3 numbers"});
  expect_input_error(mesh_of(box + " material(300)"),
                     {"Mesh/Bodies", "body 1", "material id 0..255"});
  expect_input_error(mesh_of(box + " material(one)"),
                     {"Mesh/Bodies", "body 1", "material id"});
  expect_input_error(mesh_of(box + " shift(2, 0, 0) shift(3, 0, 0)"),
                     {"Mesh/Bodies", "body 1", "twice"});
  expect_input_error(mesh_of(box + " rotate(90)"),
                     {"Mesh/Bodies", "body 1", "an angle in degrees and an axis"});
  expect_input_error(mesh_of(box + " rotate(90, 0, 0, 0)"),
                     {"Mesh/Bodies", "body 1", "zero axis"});
  expect_input_error(mesh_of(box + " rotate(90, 0, 0, 1) rotate(9, 1, 0, 0)"),
                     {"Mesh/Bodies", "body 1", "twice"});
  expect_input_error(mesh_of(box + " flat(1)"),
                     {"Mesh/Bodies", "body 1", "flat()"});
  expect_input_error(mesh_of(box + " flat() flat()"),
                     {"Mesh/Bodies", "body 1", "twice"});
  expect_input_error(mesh_of(box + " spin(90)"),
                     {"Mesh/Bodies", "body 1", "spin(90)"});
  expect_input_error(mesh_of("hyper_ball(0, 0, 0 : 1"),
                     {"Mesh/Bodies", "body 1", "not closed"});
  expect_input_error(mesh_of("shift(1, 0, 0)"),
                     {"Mesh/Bodies", "body 1", "not with a generator"});
  expect_input_error(mesh_of(box + " ; ; " + box),
                     {"Mesh/Bodies", "body 2", "is empty"});
  expect_input_error(mesh_of("hyper_ball 0, 0, 0 : 1"),
                     {"Mesh/Bodies", "body 1", "name(...)"});
  // Errors of the generators and the merge, found on making the mesh.
  expect_input_error(mesh_of(box + "; no_such_generator(1 : 2)"),
                     {"Mesh/Bodies", "body 2", "no_such_generator"});
  expect_input_error(mesh_of(box + " shift(2, 0, 0); "
                             "subdivided_hyper_rectangle(1, 1 : 0, 0 : 1)"),
                     {"Mesh/Bodies", "body 2", "failed"});
  expect_input_error(
    mesh_of(box + "; subdivided_hyper_rectangle(1000, 1000, 11 : 0, 0, 0 : "
                  "1, 1, 1) shift(5, 0, 0)"),
    {"Mesh/Bodies", "body 2", "1e7"});
  expect_input_error(mesh_of(box + "; " + box + " shift(3, 0, 0); " + box +
                             " shift(1, 0, 0)"),
                     {"Mesh/Bodies", "bodies 1", "and 3", "touch"});
  expect_input_error(mesh_of(box + " shift(0, 0, 1) material(7)"),
                     {"Materials/Material ids", "material id 7"});
}

TEST(MeshBodies, BodiesNeedAGenerator)
{
  expect_input_error(
    []() {
      parse_mesh("set Source = file\nset File = any.msh\nset Bodies = "
                 "hyper_ball(0, 0, 0 : 1)");
    },
    {"Mesh/Bodies", "Source = file"});
}
