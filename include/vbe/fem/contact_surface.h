#pragma once

#include <vbe/fem/discretization.h>

#include <deal.II/base/point.h>
#include <deal.II/base/types.h>

#include <array>
#include <string>
#include <vector>

namespace vbe
{
  /**
   * @brief The boundary of the mesh as contact primitives: the collision
   * mesh of IPC contact between bodies (PolyFEM's model).
   *
   * Each boundary face with a selected id becomes linear primitives through
   * its support points: in 3D a quadrilateral face of degree k is a k x k
   * grid of quads, each split into two triangles (Q1: 2, Q2: 8 triangles),
   * a triangular face of degree k its k^2 sub-triangles (P1: 1, P2: 4); in
   * 2D a face of degree k is k segments. A vertex is a support point: the
   * displacement's dofs there move it exactly, so the primitives follow the
   * finite-element solution at its nodes.
   *
   * The surface is replicated: every rank holds all of it, in the same
   * order, so that a pair of primitives on different ranks is found by
   * both. Its memory is O(surface size) per rank (doc/contact.md says up to
   * which size that serves).
   */
  template <int dim>
  struct ContactSurface
  {
    struct Vertex
    {
      dealii::Point<dim>                                X; // reference
      std::array<dealii::types::global_dof_index, dim> dofs;
    };
    /** Sorted by their first dof: independent of how cells are owned. */
    std::vector<Vertex> vertices;
    /** Triangles (3D) or segments (2D): dim vertex indices each. */
    std::vector<std::array<unsigned int, dim>> faces;
    /** 3D: every edge of a triangle once, with its two vertices in
     * increasing order; 2D: the segments again. */
    std::vector<std::array<unsigned int, 2>> edges;
    /** The connected component of the surface each vertex belongs to. */
    std::vector<unsigned int> component;
    unsigned int              n_components = 0;
    /** The body (connected_bodies.h: the mesh's connected part, numbered
     * as Mesh/Bodies lists them) of each vertex. A body's surface is one
     * component or, with a cavity or some of its boundary ids left out,
     * several. */
    std::vector<unsigned int> body;
    unsigned int              n_bodies = 0;
  };

  /**
   * The contact surface of @p disc on the boundary faces whose id is in
   * @p boundary_ids (empty: the whole boundary). Collective. Throws
   * std::invalid_argument for an element degree above 2, whose face nodes
   * this does not order.
   */
  template <int dim>
  ContactSurface<dim>
  extract_contact_surface(
    const Discretization<dim>                     &disc,
    const std::vector<dealii::types::boundary_id> &boundary_ids);
} // namespace vbe
