#include <vbe/energy/contact_candidates.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace vbe
{
  namespace
  {
    // A box covering more cells is not entered into the grid (its entries
    // would dominate the table) but scanned by every query.
    template <int dim>
    constexpr double max_cells_entered = dim == 2 ? 64.0 : 512.0;

    // Cell coordinates are clamped here so that a far-away box stays a
    // finite integer range; clamping is monotone, so overlapping boxes
    // still share a cell.
    constexpr double max_cell_coordinate = 1099511627776.0; // 2^40

    template <int dim> struct CellRange
    {
      std::array<std::int64_t, dim> lower;
      std::array<std::int64_t, dim> upper;
    };

    template <int dim>
    bool
    boxes_overlap(const AxisBox<dim> &a, const AxisBox<dim> &b)
    {
      for (unsigned int d = 0; d < dim; ++d)
        if (a.lower[d] > b.upper[d] || b.lower[d] > a.upper[d])
          return false;
      return true;
    }

    std::int64_t
    cell_coordinate(const double x, const double inverse_cell_size)
    {
      const double c = std::floor(x * inverse_cell_size);
      return static_cast<std::int64_t>(
          std::clamp(c, -max_cell_coordinate, max_cell_coordinate));
    }

    template <int dim>
    CellRange<dim>
    cells_of(const AxisBox<dim> &box, const double inverse_cell_size)
    {
      CellRange<dim> range;
      for (unsigned int d = 0; d < dim; ++d)
        {
          range.lower[d] = cell_coordinate(box.lower[d], inverse_cell_size);
          range.upper[d] = cell_coordinate(box.upper[d], inverse_cell_size);
        }
      return range;
    }

    // As a double: 3 axes of 2^41 cells overflow any integer.
    template <int dim>
    double
    n_cells(const CellRange<dim> &range)
    {
      double n = 1.0;
      for (unsigned int d = 0; d < dim; ++d)
        n *= double(range.upper[d] - range.lower[d] + 1);
      return n;
    }

    // Cells in lexicographic order; f(bucket) for each cell's bucket.
    template <int dim, typename F>
    void
    for_each_bucket(const CellRange<dim> &range,
                    const std::uint64_t   mask,
                    const F              &f)
    {
      std::array<std::int64_t, dim> c = range.lower;
      while (true)
        {
          // splitmix64's mixing of the combined coordinates.
          std::uint64_t h = 0;
          for (unsigned int d = 0; d < dim; ++d)
            h = (h ^ static_cast<std::uint64_t>(c[d])) * 0x9E3779B97F4A7C15ull;
          h ^= h >> 31;
          h *= 0xBF58476D1CE4E5B9ull;
          h ^= h >> 27;
          f(h & mask);
          unsigned int d = 0;
          for (; d < dim; ++d)
            {
              if (c[d] < range.upper[d])
                {
                  ++c[d];
                  break;
                }
              c[d] = range.lower[d];
            }
          if (d == dim)
            return;
        }
    }

    // Twice the mean largest side: an ordinary box covers 1 or 2 cells per
    // axis. (Measured on cube surfaces of 1k to 100k triangles: 1.5 to 3
    // times the mean are alike, 1 time is up to 25% slower at 100k, where
    // more entries cost more cache misses.)
    template <int dim>
    double
    cell_size_for(const std::vector<AxisBox<dim>> &boxes)
    {
      double sum = 0.0;
      for (const auto &box : boxes)
        {
          double side = 0.0;
          for (unsigned int d = 0; d < dim; ++d)
            side = std::max(side, box.upper[d] - box.lower[d]);
          sum += side;
        }
      const double size = 2.0 * sum / std::max<std::size_t>(boxes.size(), 1);
      // Boxes of size 0 (d_hat = 0, static points): any cell size works.
      return size > 0.0 && std::isfinite(1.0 / size) ? size : 1.0;
    }

    // The box of some surface vertices at x0 and x1, inflated by margin.
    template <int dim, std::size_t n>
    AxisBox<dim>
    swept_box(const std::array<unsigned int, n>     &vertices,
              const std::vector<dealii::Point<dim>> &x0,
              const std::vector<dealii::Point<dim>> &x1,
              const double                           margin)
    {
      AxisBox<dim> box{x0[vertices[0]], x0[vertices[0]]};
      for (const unsigned int v : vertices)
        for (const auto *x : {&x0[v], &x1[v]})
          for (unsigned int d = 0; d < dim; ++d)
            {
              box.lower[d] = std::min(box.lower[d], (*x)[d]);
              box.upper[d] = std::max(box.upper[d], (*x)[d]);
            }
      for (unsigned int d = 0; d < dim; ++d)
        {
          box.lower[d] -= margin;
          box.upper[d] += margin;
        }
      return box;
    }

    template <int dim>
    void
    check_input(const ContactSurface<dim>             &surface,
                const std::vector<dealii::Point<dim>> &x0,
                const std::vector<dealii::Point<dim>> &x1,
                const double                           d_hat,
                const bool                             self_contact)
    {
      const std::size_t n = surface.vertices.size();
      if (x0.size() != n || x1.size() != n)
        throw std::invalid_argument(
            "find_contact_candidates: " + std::to_string(n) +
            " surface vertices but " + std::to_string(x0.size()) + " and " +
            std::to_string(x1.size()) + " positions");
      if (!(d_hat >= 0.0) || !std::isfinite(d_hat))
        throw std::invalid_argument(
            "find_contact_candidates: d_hat must be finite and >= 0");
      if (!self_contact && surface.component.size() != n)
        throw std::invalid_argument(
            "find_contact_candidates: without self-contact every vertex "
            "needs its component");
      for (const auto *x : {&x0, &x1})
        for (const auto &p : *x)
          for (unsigned int d = 0; d < dim; ++d)
            if (!std::isfinite(p[d]))
              throw std::invalid_argument(
                  "find_contact_candidates: a position is not finite");
    }

    template <std::size_t n>
    bool
    contains(const std::array<unsigned int, n> &primitive,
             const unsigned int                 vertex)
    {
      return std::find(primitive.begin(), primitive.end(), vertex) !=
             primitive.end();
    }

    bool
    share_a_vertex(const std::array<unsigned int, 2> &a,
                   const std::array<unsigned int, 2> &b)
    {
      return a[0] == b[0] || a[0] == b[1] || a[1] == b[0] || a[1] == b[1];
    }
  } // namespace

  template <int dim>
  void
  ContactCandidateFinder<dim>::find(const ContactSurface<dim> &surface,
                                    const std::vector<dealii::Point<dim>> &x0,
                                    const std::vector<dealii::Point<dim>> &x1,
                                    const double       d_hat,
                                    const bool         self_contact,
                                    ContactCandidates &out)
  {
    check_input(surface, x0, x1, d_hat, self_contact);
    out.vertex_face.clear();
    out.edge_edge.clear();
    const double margin = d_hat / 2;

    vertex_boxes.resize(surface.vertices.size());
    for (unsigned int v = 0; v < vertex_boxes.size(); ++v)
      vertex_boxes[v] =
          swept_box<dim, 1>(std::array<unsigned int, 1>{{v}}, x0, x1, margin);
    face_boxes.resize(surface.faces.size());
    for (unsigned int f = 0; f < face_boxes.size(); ++f)
      face_boxes[f] = swept_box(surface.faces[f], x0, x1, margin);
    find_vertex_face(surface, self_contact, out);

    if constexpr (dim == 3)
      {
        edge_boxes.resize(surface.edges.size());
        for (unsigned int e = 0; e < edge_boxes.size(); ++e)
          edge_boxes[e] = swept_box(surface.edges[e], x0, x1, margin);
        find_edge_edge(surface, self_contact, out);
      }
  }

  template <int dim>
  void
  ContactCandidateFinder<dim>::build_grid(
      const std::vector<AxisBox<dim>> &boxes)
  {
    entered_boxes = &boxes;
    grid.oversized.clear();
    last_stamp.assign(boxes.size(), 0);

    grid.inverse_cell_size = 1.0 / cell_size_for(boxes);

    std::size_t n_entries = 0;
    for (unsigned int j = 0; j < boxes.size(); ++j)
      {
        const double n = n_cells(cells_of(boxes[j], grid.inverse_cell_size));
        if (n > max_cells_entered<dim>)
          grid.oversized.push_back(j);
        else
          n_entries += static_cast<std::size_t>(n);
      }
    // About two buckets per entry keeps collisions rare.
    std::size_t table_size = 1;
    while (table_size < 2 * n_entries)
      table_size *= 2;
    if (table_size > (std::size_t(1) << 32))
      throw std::length_error("find_contact_candidates: too many grid cells");
    grid.mask = table_size - 1;

    // Each entry's bucket, then a counting sort of the entries into their
    // buckets, in box order.
    grid.bucket_start.assign(table_size + 1, 0);
    entry_bucket.clear();
    entry_box.clear();
    auto next_oversized = grid.oversized.begin();
    for (unsigned int j = 0; j < boxes.size(); ++j)
      if (next_oversized != grid.oversized.end() && *next_oversized == j)
        ++next_oversized;
      else
        for_each_bucket<dim>(cells_of(boxes[j], grid.inverse_cell_size),
                             grid.mask,
                             [&](const std::uint64_t b) {
                               entry_bucket.push_back(b);
                               entry_box.push_back(j);
                               ++grid.bucket_start[b + 1];
                             });
    for (std::size_t b = 0; b < table_size; ++b)
      grid.bucket_start[b + 1] += grid.bucket_start[b];
    // Filling advances each bucket's start to its end = the next's start.
    grid.entries.resize(n_entries);
    for (std::size_t k = 0; k < n_entries; ++k)
      grid.entries[grid.bucket_start[entry_bucket[k]]++] = entry_box[k];
    for (std::size_t b = table_size; b > 0; --b)
      grid.bucket_start[b] = grid.bucket_start[b - 1];
    grid.bucket_start[0] = 0;
  }

  template <int dim>
  template <typename Visitor>
  void
  ContactCandidateFinder<dim>::for_each_overlap(
      const AxisBox<dim> &query_box,
      const unsigned int  first_partner,
      const unsigned int  stamp,
      const Visitor      &visit)
  {
    const auto &boxes = *entered_boxes;
    const auto  range = cells_of(query_box, grid.inverse_cell_size);
    // Walking more cells than there are boxes costs more than a scan.
    if (n_cells(range) > double(boxes.size()))
      {
        for (unsigned int j = first_partner; j < boxes.size(); ++j)
          if (boxes_overlap(query_box, boxes[j]))
            visit(j);
        return;
      }
    // Buckets and the oversized list are in increasing box order: walked
    // from their ends, they stop at the first box below first_partner.
    for_each_bucket<dim>(range, grid.mask, [&](const std::uint64_t b) {
      for (unsigned int i = grid.bucket_start[b + 1]; i > grid.bucket_start[b];)
        {
          const unsigned int j = grid.entries[--i];
          if (j < first_partner)
            break;
          if (last_stamp[j] == stamp)
            continue; // seen in another cell or a colliding bucket
          last_stamp[j] = stamp;
          if (boxes_overlap(query_box, boxes[j]))
            visit(j);
        }
    });
    for (auto j = grid.oversized.rbegin();
         j != grid.oversized.rend() && *j >= first_partner;
         ++j)
      if (boxes_overlap(query_box, boxes[*j]))
        visit(*j);
  }

  template <int dim>
  void
  ContactCandidateFinder<dim>::find_vertex_face(
      const ContactSurface<dim> &surface,
      const bool                 self_contact,
      ContactCandidates         &out)
  {
    build_grid(face_boxes);
    for (unsigned int v = 0; v < vertex_boxes.size(); ++v)
      {
        partners.clear();
        for_each_overlap(vertex_boxes[v], 0, v + 1, [&](const unsigned int f) {
          const auto &face = surface.faces[f];
          if (contains(face, v) ||
              (!self_contact &&
               surface.component[v] == surface.component[face[0]]))
            return;
          partners.push_back(f);
        });
        // Sorted per vertex, vertices in order: sorted overall.
        std::sort(partners.begin(), partners.end());
        for (const unsigned int f : partners)
          out.vertex_face.push_back({{v, f}});
      }
  }

  template <int dim>
  void
  ContactCandidateFinder<dim>::find_edge_edge(
      const ContactSurface<dim> &surface,
      const bool                 self_contact,
      ContactCandidates         &out)
  {
    build_grid(edge_boxes);
    for (unsigned int a = 0; a < edge_boxes.size(); ++a)
      {
        partners.clear();
        const auto &edge_a = surface.edges[a];
        // Each pair once, from its smaller index.
        for_each_overlap(
            edge_boxes[a], a + 1, a + 1, [&](const unsigned int b) {
              const auto &edge_b = surface.edges[b];
              if (share_a_vertex(edge_a, edge_b) ||
                  (!self_contact && surface.component[edge_a[0]] ==
                                        surface.component[edge_b[0]]))
                return;
              partners.push_back(b);
            });
        std::sort(partners.begin(), partners.end());
        for (const unsigned int b : partners)
          out.edge_edge.push_back({{a, b}});
      }
  }

  template <int dim>
  ContactCandidates
  find_contact_candidates(const ContactSurface<dim>             &surface,
                          const std::vector<dealii::Point<dim>> &x0,
                          const std::vector<dealii::Point<dim>> &x1,
                          const double                           d_hat,
                          const bool                             self_contact)
  {
    ContactCandidateFinder<dim> finder;
    ContactCandidates           candidates;
    finder.find(surface, x0, x1, d_hat, self_contact, candidates);
    return candidates;
  }

  template class ContactCandidateFinder<2>;
  template class ContactCandidateFinder<3>;
  template ContactCandidates
  find_contact_candidates(const ContactSurface<2> &,
                          const std::vector<dealii::Point<2>> &,
                          const std::vector<dealii::Point<2>> &,
                          double,
                          bool);
  template ContactCandidates
  find_contact_candidates(const ContactSurface<3> &,
                          const std::vector<dealii::Point<3>> &,
                          const std::vector<dealii::Point<3>> &,
                          double,
                          bool);
} // namespace vbe
