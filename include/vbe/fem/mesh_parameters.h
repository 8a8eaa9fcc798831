#pragma once

#include <vbe/base/parameter_tools.h>

#include <string>
#include <utility>
#include <vector>

namespace vbe
{
  /** Section "Mesh": where the coarse mesh comes from and how often it is
   * refined. */
  struct MeshParameters
  {
    std::string  source; // "generator" or "file"
    std::string  generator_name;
    std::string  generator_arguments;
    std::string  file; // resolved against the scene file's folder
    /** How gmsh meshes a geometry File (.geo, .step, ...) at run time;
     * the defaults leave the geometry's own choices. */
    struct GmshMeshing
    {
      double       mesh_size     = 0; // Mesh size (m); 0: the geometry's
      unsigned int element_order = 1;
      std::string  recombine     = "none"; // none|recombine|subdivide
      std::string  algorithm        = "default"; // surfaces (2D)
      std::string  volume_algorithm = "default"; // volumes (3D)
      /** Geometry numbers: constants of the .geo, as gmsh -setnumber. */
      std::vector<std::pair<std::string, double>> numbers;
    };
    GmshMeshing gmsh;
    /** Generated hypercubes split into simplices (Cell type = simplex). */
    bool         simplex_generator = false;
    unsigned int global_refinements = 0;
    /** A box whose cells get a material id. */
    struct MaterialRegion
    {
      unsigned int        id = 0;
      std::vector<double> lower, upper;
    };
    std::vector<MaterialRegion> material_regions;
    /** One body of Mesh/Bodies: a generator call, shifted, of one
     * material. */
    struct Body
    {
      std::string         text; // as written in the entry, for errors
      std::string         generator_name;
      std::string         generator_arguments;
      std::vector<double> shift; // one number per dimension; empty: none
      /** rotate(...): the angle in degrees, then (3D) the axis; empty:
       * none. Applied about the origin, before the shift. */
      std::vector<double> rotation;
      unsigned int        material_id = 0;
      /** flat(): the body's manifolds dropped, its coarse cells refined
       * flat (a polyhedron); otherwise they follow it rotated and shifted. */
      bool flat = false;
    };
    /** Mesh/Bodies; empty: the one body of Generator and its arguments. */
    std::vector<Body> bodies;

    /** Declares subsection "Mesh" in the current one. */
    static void
    declare_parameters(dealii::ParameterHandler &prm,
                       unsigned int              dimension = 3);

    /** Reads subsection "Mesh"; checks the regions, the syntax of the
     * bodies and that File exists. */
    void
    parse_parameters(dealii::ParameterHandler &prm, const ParseContext &context);
  };

  /** True for a file that gmsh meshes at run time (.geo, .step, .stp,
   * .brep, .iges, .igs; any case), false for a mesh (.msh) or anything
   * else. */
  bool
  is_gmsh_geometry(const std::string &file);
} // namespace vbe
