#pragma once

#include <vbe/fem/contact_surface.h>

#include <deal.II/base/point.h>

#include <array>
#include <cstdint>
#include <vector>

/**
 * @file
 * The broad phase of IPC contact between bodies: the pairs of surface
 * primitives that may come within d_hat of each other during a step.
 *
 * What is guaranteed. Each vertex moves on the straight path
 * x(t) = (1 - t) x0 + t x1, t in [0, 1]. A primitive's box is the
 * axis-aligned bounding box of its vertices at x0 and at x1, inflated by
 * d_hat / 2 on every side; it contains the primitive at every t (a point of
 * it at t is a convex combination of its vertices' x0 and x1). So if two
 * primitives are at a Euclidean distance < d_hat at some t, their points
 * closest at t differ by < d_hat along every axis and the two boxes overlap.
 * The candidates are exactly the pairs whose (closed) boxes overlap, minus
 * the exclusions: the result contains every pair that comes within d_hat
 * on the path, and also pairs that do not (boxes are a coarse bound: a
 * diagonal or fast-moving primitive's box is large).
 *
 * The pairs: in 3D vertex-triangle and edge-edge, in 2D vertex-segment.
 * Excluded: a vertex and a face that contains it, two edges that share a
 * vertex, and with self_contact = false every pair whose two primitives
 * lie on the same component of the surface (ContactSurface::component).
 *
 * The algorithm is a uniform spatial hash (Teschner et al. 2003): the faces
 * (edges) are entered into every grid cell their box overlaps, cells hashed
 * into a table of buckets stored as one compressed array, and each vertex
 * (edge) visits the buckets of its own box's cells; the exact box test then
 * decides, so hash collisions cost time but never change the answer. The
 * cell size is twice the mean largest side of the entered boxes, so a box
 * of ordinary size covers 1 or 2 cells per axis and a query is O(1)
 * expected: O(n) for n primitives of similar size. Why a hash and not
 * sort-and-sweep: on a surface in 3D a slab along the sweep axis holds
 * O(sqrt n) primitives, and all of a flat part perpendicular to it, so
 * the sweep is O(n^1.5) to O(n^2) (on the cube surface of 100k triangles
 * it tests 8e8 intervals for the edges alone: 4 s). Why not a BVH: it is
 * O(n log n) and copes better with very uneven sizes, but needs a tree
 * build per step where the hash needs two linear passes (boost's packed
 * R-tree took 2-3 times as long as this whole search for the edge pairs
 * alone on the same surface). A box that would cover more than
 * 8^dim cells (a fast or huge primitive) is kept on a short list that every
 * query scans, and a query box covering more cells than there are entered
 * primitives scans them all, so no box costs more than O(n).
 *
 * Determinism: the pairs are sorted by (first, second) index, so the result
 * depends only on the surface, x0, x1, d_hat and the flag, never on the
 * hash; a permutation of the vertices gives the same pairs up to the
 * renumbering.
 */

namespace vbe
{
  /** Candidate pairs as indices into a ContactSurface, sorted. */
  struct ContactCandidates
  {
    /** (vertex, face): vertex-triangle in 3D, vertex-segment in 2D. */
    std::vector<std::array<unsigned int, 2>> vertex_face;
    /** (edge a, edge b) with a < b; empty in 2D. */
    std::vector<std::array<unsigned int, 2>> edge_edge;
  };

  /** An axis-aligned box. */
  template <int dim> struct AxisBox
  {
    dealii::Point<dim> lower;
    dealii::Point<dim> upper;
  };

  /**
   * @brief Finds contact candidates, keeping its buffers between calls so
   * that a search per Newton iteration or step allocates (almost) nothing.
   */
  template <int dim> class ContactCandidateFinder
  {
  public:
    /**
     * The candidate pairs of @p surface for the step from @p x0 to @p x1
     * (one position per surface vertex; pass x1 = x0 for a static query)
     * and the distance @p d_hat >= 0, written into @p out (its previous
     * contents are replaced). @p self_contact = false keeps only pairs
     * between different components. Throws std::invalid_argument if the
     * sizes do not match the surface or d_hat is negative or not finite.
     */
    void
    find(const ContactSurface<dim>             &surface,
         const std::vector<dealii::Point<dim>> &x0,
         const std::vector<dealii::Point<dim>> &x1,
         double                                 d_hat,
         bool                                   self_contact,
         ContactCandidates                     &out);

  private:
    /** The grid's entered boxes in a compressed bucket array. */
    struct Grid
    {
      double inverse_cell_size = 1.0;
      /** Table size - 1 (a power of two minus one). */
      std::uint64_t mask = 0;
      /** bucket b holds entries[bucket_start[b] .. bucket_start[b + 1]). */
      std::vector<unsigned int> bucket_start;
      std::vector<unsigned int> entries;
      /** Boxes too large to enter: scanned by every query. */
      std::vector<unsigned int> oversized;
    };

    /** Builds grid over boxes (faces or edges). */
    void
    build_grid(const std::vector<AxisBox<dim>> &boxes);

    /**
     * Calls @p visit(j) once for every entered box j >= @p first_partner
     * that overlaps @p query_box (the bucket walk plus the exact box test),
     * in no particular order; @p stamp must differ from every earlier
     * query's.
     */
    template <typename Visitor>
    void
    for_each_overlap(const AxisBox<dim> &query_box,
                     unsigned int        first_partner,
                     unsigned int        stamp,
                     const Visitor      &visit);

    void
    find_vertex_face(const ContactSurface<dim> &surface,
                     bool                       self_contact,
                     ContactCandidates         &out);

    void
    find_edge_edge(const ContactSurface<dim> &surface,
                   bool                       self_contact,
                   ContactCandidates         &out);

    std::vector<AxisBox<dim>>        vertex_boxes;
    std::vector<AxisBox<dim>>        face_boxes;
    std::vector<AxisBox<dim>>        edge_boxes;
    const std::vector<AxisBox<dim>> *entered_boxes = nullptr;
    Grid                             grid;
    /** last_stamp[j]: the last query that saw entered box j. */
    std::vector<unsigned int> last_stamp;
    /** While building: each entry's bucket and box, in box order. */
    std::vector<std::uint32_t> entry_bucket;
    std::vector<unsigned int>  entry_box;
    /** One query's partners before sorting. */
    std::vector<unsigned int> partners;
  };

  /** One search with a temporary finder (see ContactCandidateFinder). */
  template <int dim>
  ContactCandidates
  find_contact_candidates(const ContactSurface<dim>             &surface,
                          const std::vector<dealii::Point<dim>> &x0,
                          const std::vector<dealii::Point<dim>> &x1,
                          double                                 d_hat,
                          bool                                   self_contact);
} // namespace vbe
