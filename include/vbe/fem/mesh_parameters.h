#pragma once

#include <vbe/base/parameter_tools.h>

#include <string>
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
} // namespace vbe
