// A geometry Mesh/File meshed by the gmsh API (src/fem/gmsh_mesher.cc):
// Cook's membrane's .geo gives the shipped .msh, cell by cell and face by
// face (every boundary id, which the scene tests see only as a set);
// Geometry numbers act as gmsh -setnumber (the text is the shipped N = 4
// .msh byte for byte); gmsh's errors are GmshFailures; the file kinds and
// the meshing entries a .msh refuses.

#include <vbe/base/input_error.h>
#include <vbe/fem/gmsh_mesher.h>
#include <vbe/fem/mesh_factory.h>
#include <vbe/fem/mesh_parameters.h>

#include <deal.II/base/parameter_handler.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

namespace
{
  using namespace vbe;

  // The repository's meshes/ folder, from this file's place in it.
  std::string
  shipped(const std::string &name)
  {
    return (std::filesystem::path(__FILE__).parent_path().parent_path()
              .parent_path() /
            "meshes" / name)
      .string();
  }

  MeshParameters
  parse_mesh(const std::string &entries)
  {
    dealii::ParameterHandler prm;
    MeshParameters::declare_parameters(prm, 2);
    prm.parse_input_from_string("subsection Mesh\nset Source = file\n" +
                                entries + "\nend\n");
    MeshParameters mesh;
    mesh.parse_parameters(prm, ParseContext{"unit-test", 2});
    return mesh;
  }

  dealii::Triangulation<2>
  coarse_mesh(const std::string &file)
  {
    DiscretizationSettings s;
    s.file                 = "unit-test";
    s.dimension            = 2;
    s.mesh                 = parse_mesh("set File = " + file);
    s.defined_material_ids = {1};
    dealii::Triangulation<2> tria;
    create_coarse_mesh(s, tria);
    return tria;
  }

  std::string
  bytes_of(const std::string &file)
  {
    std::ostringstream text;
    text << std::ifstream(file).rdbuf();
    return text.str();
  }
} // namespace

TEST(GmshMesher, CooksGeometryIsTheShippedMeshFaceByFace)
{
  const auto geo = coarse_mesh(shipped("cooks_membrane.geo"));
  const auto msh = coarse_mesh(shipped("cooks_membrane_16.msh"));
  ASSERT_EQ(geo.n_active_cells(), 256u);
  ASSERT_EQ(geo.n_active_cells(), msh.n_active_cells());
  unsigned int boundary_faces = 0;
  for (auto a = geo.begin_active(), b = msh.begin_active(); a != geo.end();
       ++a, ++b)
    {
      EXPECT_EQ(a->material_id(), 1u);
      EXPECT_EQ(a->material_id(), b->material_id());
      for (const unsigned int v : a->vertex_indices())
        EXPECT_EQ(a->vertex(v).distance(b->vertex(v)), 0.0);
      for (const unsigned int f : a->face_indices())
        {
          EXPECT_EQ(a->face(f)->at_boundary(), b->face(f)->at_boundary());
          if (a->face(f)->at_boundary())
            {
              EXPECT_EQ(a->face(f)->boundary_id(), b->face(f)->boundary_id());
              ++boundary_faces;
            }
        }
    }
  EXPECT_EQ(boundary_faces, 4u * 16u);
}

TEST(GmshMesher, GeometryNumbersAreGmshSetnumber)
{
  MeshParameters::GmshMeshing meshing;
  meshing.numbers = {{"N", 4}};
  EXPECT_EQ(mesh_geometry(shipped("cooks_membrane.geo"), 2, meshing),
            bytes_of(shipped("cooks_membrane_4.msh")));
}

TEST(GmshMesher, GmshErrorsAreGmshFailures)
{
  const auto folder = std::filesystem::temp_directory_path() /
                      ("vbe_gmsh_unit_" + std::to_string(::getpid()));
  std::filesystem::create_directories(folder);
  const std::string bad = (folder / "bad.geo").string();
  std::ofstream(bad) << "Point(1) = {0, 0, 0};\nLine(1) = {1, 2\n";
  const std::string curves = (folder / "curves.geo").string();
  std::ofstream(curves) << "Point(1) = {0, 0, 0};\nPoint(2) = {1, 0, 0};\n"
                           "Line(1) = {1, 2};\n";
  const MeshParameters::GmshMeshing defaults;
  const auto failure = [&](const std::string &file) -> std::string {
    try
      {
        mesh_geometry(file, 2, defaults);
      }
    catch (const GmshFailure &e)
      {
        return e.what();
      }
    return "";
  };
  EXPECT_NE(failure(bad).find("syntax error"), std::string::npos);
  EXPECT_NE(failure(curves).find("no 2D elements"), std::string::npos);
  std::filesystem::remove_all(folder);
}

TEST(GmshMesher, FileKindsAndEntriesForGeometriesOnly)
{
  for (const char *geometry :
       {"a.geo", "b.GEO", "c.step", "d.Stp", "e.brep", "f.iges", "g.igs"})
    EXPECT_TRUE(is_gmsh_geometry(geometry)) << geometry;
  for (const char *other : {"a.msh", "b.stl", "c", "d.geo.txt"})
    EXPECT_FALSE(is_gmsh_geometry(other)) << other;
  const auto refused = [](const std::string &entries) -> std::string {
    try
      {
        parse_mesh(entries);
      }
    catch (const InputError &e)
      {
        return e.what();
      }
    return "";
  };
  const std::string msh = "set File = " + shipped("cooks_membrane_4.msh");
  EXPECT_NE(refused(msh + "\nset Mesh size = 1").find("Mesh/Mesh size"),
            std::string::npos);
  EXPECT_NE(refused(msh + "\nset Geometry numbers = N = 2")
              .find("Mesh/Geometry numbers"),
            std::string::npos);
  EXPECT_EQ(refused(msh), "");
  const std::string geo = "set File = " + shipped("cooks_membrane.geo");
  EXPECT_NE(refused(geo + "\nset Geometry numbers = N 2").find("name = number"),
            std::string::npos);
  EXPECT_EQ(refused(geo + "\nset Geometry numbers = N = 2; h_1 = 0.5"), "");
}
