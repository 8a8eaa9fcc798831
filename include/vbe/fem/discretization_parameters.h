#pragma once

#include <vbe/base/parameter_tools.h>

#include <deal.II/base/types.h>

#include <string>
#include <vector>

namespace vbe
{
  /** Section "Discretization": finite element and quadrature choices. */
  struct DiscretizationParameters
  {
    unsigned int fe_degree         = 1;
    unsigned int quadrature_points = 0; // per direction; 0 means degree + 1
    bool         lumped_mass       = false;
    /** Isoparametric mapping on meshes with curved manifolds. */
    bool         curved_geometry   = true;
    unsigned int assembly_threads  = 0; // 0: cores / MPI ranks on the node
    double       memory_limit_gib  = 0; // per rank; 0: available / ranks

    static void
    declare_parameters(dealii::ParameterHandler &prm);
    void
    parse_parameters(dealii::ParameterHandler &prm, const ParseContext &context);
  };

  /** Section "Boundary conditions": clamped and prescribed-motion
   * boundaries, which the Discretization turns into constraints. */
  struct BoundaryParameters
  {
    std::vector<dealii::types::boundary_id> clamped_ids;
    std::vector<dealii::types::boundary_id> prescribed_ids;
    std::string prescribed_displacement; // dim expressions of x, y, z, t

    static void
    declare_parameters(dealii::ParameterHandler &prm,
                       unsigned int              dimension = 3);
    /** Also checks that no id is both clamped and prescribed. */
    void
    parse_parameters(dealii::ParameterHandler &prm, const ParseContext &context);
    /** Evaluates the displacement expressions once (after every section is
     * read, so that the cheap checks report first). */
    void
    check_expressions(const ParseContext &context) const;
  };
} // namespace vbe
