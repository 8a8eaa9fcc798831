#include <vbe/fem/connected_bodies.h>

#include <deal.II/base/mpi.h>
#include <deal.II/distributed/fully_distributed_tria.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/lac/la_parallel_vector.h>

#include <algorithm>
#include <limits>
#include <numeric>

namespace vbe
{
  namespace
  {
    // Union-find with path halving; a set is named by its smallest member.
    class DisjointSets
    {
    public:
      explicit DisjointSets(const std::size_t n) : parent(n)
      {
        std::iota(parent.begin(), parent.end(), std::size_t(0));
      }

      std::size_t
      find(std::size_t i)
      {
        while (parent[i] != i)
          {
            parent[i] = parent[parent[i]];
            i         = parent[i];
          }
        return i;
      }

      void
      join(std::size_t a, std::size_t b)
      {
        a = find(a);
        b = find(b);
        if (a != b)
          parent[std::max(a, b)] = std::min(a, b);
      }

    private:
      std::vector<std::size_t> parent;
    };

    // The ghosts are exchanged as doubles (deal.II's distributed vector),
    // which hold the integer labels exactly below 2^53.
    constexpr double exact_integer_limit = 9007199254740992.0;

    /**
     * The place of @p cell's coarse cell in the mesh as it was generated or
     * read, the same for every partition: p4est numbers its trees (the
     * CellIds) in an order of its own but keeps the coarse cells in input
     * order on every rank; a fully distributed mesh holds only some coarse
     * cells, under the ids of the flattened input mesh, whose order is that
     * of the input's coarse cells.
     */
    template <typename CellIterator>
    double
    input_place(const CellIterator &cell, const bool fully_distributed)
    {
      if (fully_distributed)
        return cell->id().get_coarse_cell_id();
      auto coarse = cell;
      while (coarse->level() > 0)
        coarse = coarse->parent();
      return coarse->index();
    }

    /**
     * For every locally relevant dof (by its place in @p relevant), the
     * root of its component among the owned and ghost cells, and for every
     * root the smallest input_place of the component's cells.
     */
    template <int dim>
    void
    find_local_components(const dealii::DoFHandler<dim> &dof_handler,
                          const dealii::IndexSet        &relevant,
                          std::vector<std::size_t>      &root,
                          std::vector<double>           &seed)
    {
      const bool fully_distributed =
          dynamic_cast<
              const dealii::parallel::fullydistributed::Triangulation<dim> *>(
              &dof_handler.get_triangulation()) != nullptr;
      DisjointSets                                 sets(relevant.n_elements());
      std::vector<dealii::types::global_dof_index> indices;
      const auto for_each_local_cell = [&](const auto &action) {
        for (const auto &cell : dof_handler.active_cell_iterators())
          if (!cell->is_artificial())
            {
              indices.resize(cell->get_fe().n_dofs_per_cell());
              cell->get_dof_indices(indices);
              action(cell);
            }
      };
      for_each_local_cell([&](const auto &) {
        const auto first = relevant.index_within_set(indices[0]);
        for (const auto dof : indices)
          sets.join(first, relevant.index_within_set(dof));
      });
      root.resize(relevant.n_elements());
      for (std::size_t i = 0; i < root.size(); ++i)
        root[i] = sets.find(i);
      seed.assign(relevant.n_elements(),
                  std::numeric_limits<double>::infinity());
      for_each_local_cell([&](const auto &cell) {
        const double place = input_place(cell, fully_distributed);
        AssertThrow(
            place < exact_integer_limit,
            dealii::ExcMessage("more coarse cells than labels hold exactly"));
        auto &s = seed[root[relevant.index_within_set(indices[0])]];
        s       = std::min(s, place);
      });
    }

    /**
     * Label propagation: every owned dof ends with the smallest input_place
     * of its body's cells. Each round a local component takes the minimum of
     * its seed and of the labels it sees (owned and ghost), and writes it
     * into its owned dofs. The owner of a dof sees every cell around it
     * (ghost layer), so each round moves a label at least one cell
     * further, and it ends after about as many rounds as ranks a body
     * crosses.
     */
    void
    propagate_labels(const dealii::IndexSet         &relevant,
                     const std::vector<std::size_t> &root,
                     const std::vector<double>      &seed,
                     dealii::LinearAlgebra::distributed::Vector<double> &labels,
                     const MPI_Comm                                      comm)
    {
      const auto               &partitioner = *labels.get_partitioner();
      std::vector<unsigned int> vector_index(relevant.n_elements());
      std::vector<bool>         owned(relevant.n_elements());
      std::size_t               i = 0;
      for (const auto dof : relevant)
        {
          vector_index[i] = partitioner.global_to_local(dof);
          owned[i]        = partitioner.in_local_range(dof);
          ++i;
        }
      labels = std::numeric_limits<double>::infinity();
      labels.update_ghost_values();
      std::vector<double> component_min;
      for (;;)
        {
          component_min = seed;
          for (i = 0; i < root.size(); ++i)
            component_min[root[i]] = std::min(
                component_min[root[i]], labels.local_element(vector_index[i]));
          bool changed = false;
          for (i = 0; i < root.size(); ++i)
            if (owned[i] &&
                component_min[root[i]] < labels.local_element(vector_index[i]))
              {
                labels.local_element(vector_index[i]) = component_min[root[i]];
                changed                               = true;
              }
          if (!dealii::Utilities::MPI::logical_or(changed, comm))
            return;
          labels.update_ghost_values();
        }
    }

    // Bounding box of the vertices of each body's owned cells, reduced
    // over the ranks.
    template <int dim>
    std::vector<dealii::BoundingBox<dim>>
    body_boxes(const dealii::DoFHandler<dim> &dof_handler,
               const std::vector<double>     &sorted_labels,
               const dealii::LinearAlgebra::distributed::Vector<double> &labels,
               const MPI_Comm                                            comm)
    {
      const std::size_t   n = sorted_labels.size();
      std::vector<double> lower(n * dim, std::numeric_limits<double>::max());
      std::vector<double> upper(n * dim, -std::numeric_limits<double>::max());
      std::vector<dealii::types::global_dof_index> indices;
      for (const auto &cell : dof_handler.active_cell_iterators())
        if (cell->is_locally_owned())
          {
            indices.resize(cell->get_fe().n_dofs_per_cell());
            cell->get_dof_indices(indices);
            const std::size_t b = std::lower_bound(sorted_labels.begin(),
                                                   sorted_labels.end(),
                                                   labels(indices[0])) -
                                  sorted_labels.begin();
            for (const unsigned int v : cell->vertex_indices())
              for (unsigned int d = 0; d < dim; ++d)
                {
                  lower[b * dim + d] =
                      std::min(lower[b * dim + d], cell->vertex(v)[d]);
                  upper[b * dim + d] =
                      std::max(upper[b * dim + d], cell->vertex(v)[d]);
                }
          }
      dealii::Utilities::MPI::min(lower, comm, lower);
      dealii::Utilities::MPI::max(upper, comm, upper);
      std::vector<dealii::BoundingBox<dim>> boxes;
      for (std::size_t b = 0; b < n; ++b)
        {
          dealii::Point<dim> lo, hi;
          for (unsigned int d = 0; d < dim; ++d)
            {
              lo[d] = lower[b * dim + d];
              hi[d] = upper[b * dim + d];
            }
          boxes.emplace_back(std::make_pair(lo, hi));
        }
      return boxes;
    }
  } // namespace

  template <int dim>
  ConnectedBodies<dim>
  find_connected_bodies(const dealii::DoFHandler<dim> &dof_handler)
  {
    const MPI_Comm comm = dof_handler.get_triangulation().get_communicator();
    ConnectedBodies<dim> bodies;
    bodies.owned_dofs = dof_handler.locally_owned_dofs();
    dealii::IndexSet relevant;
    dealii::DoFTools::extract_locally_relevant_dofs(dof_handler, relevant);

    std::vector<std::size_t> root;
    std::vector<double>      seed;
    find_local_components(dof_handler, relevant, root, seed);
    dealii::LinearAlgebra::distributed::Vector<double> labels(
        bodies.owned_dofs, relevant, comm);
    propagate_labels(relevant, root, seed, labels, comm);

    // One label per body, the same on every rank: their sorted list
    // numbers the bodies.
    std::vector<double> local_labels(
        labels.begin(), labels.begin() + bodies.owned_dofs.n_elements());
    std::sort(local_labels.begin(), local_labels.end());
    local_labels.erase(std::unique(local_labels.begin(), local_labels.end()),
                       local_labels.end());
    std::vector<double> sorted_labels;
    for (const auto &from_rank :
         dealii::Utilities::MPI::all_gather(comm, local_labels))
      sorted_labels.insert(
          sorted_labels.end(), from_rank.begin(), from_rank.end());
    std::sort(sorted_labels.begin(), sorted_labels.end());
    sorted_labels.erase(std::unique(sorted_labels.begin(), sorted_labels.end()),
                        sorted_labels.end());
    bodies.n_bodies = sorted_labels.size();

    bodies.body_of_owned_dof.resize(bodies.owned_dofs.n_elements());
    for (std::size_t i = 0; i < bodies.body_of_owned_dof.size(); ++i)
      bodies.body_of_owned_dof[i] = std::lower_bound(sorted_labels.begin(),
                                                     sorted_labels.end(),
                                                     labels.local_element(i)) -
                                    sorted_labels.begin();
    bodies.bounding_boxes =
        body_boxes(dof_handler, sorted_labels, labels, comm);
    return bodies;
  }

  template ConnectedBodies<2>
  find_connected_bodies(const dealii::DoFHandler<2> &);
  template ConnectedBodies<3>
  find_connected_bodies(const dealii::DoFHandler<3> &);
} // namespace vbe
