#include <vbe/energy/incremental_potential.h>
#include <vbe/energy/matrix_free_energy.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/tensor.h>
#include <deal.II/base/work_stream.h>
#include <deal.II/grid/filtered_iterator.h>

#include <Epetra_CrsMatrix.h>
#include <Epetra_FEVector.h>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <limits>
#include <optional>
#include <stdexcept>

namespace vbe
{
  template <int dim>
  IncrementalPotential<dim>::IncrementalPotential(
    const Discretization<dim> &discretization)
    : disc(discretization)
  {}

  template <int dim>
  void
  IncrementalPotential<dim>::copy_ghosted(const VectorType &from,
                                          VectorType       &to) const
  {
    // Allocated when first needed: the matrix-free evaluation never is.
    if (to.size() == 0)
      disc.reinit_ghosted_vector(to);
    to = from;
  }

  template <int dim>
  IncrementalPotential<dim>::~IncrementalPotential() = default;

  template <int dim>
  void
  IncrementalPotential<dim>::use_matrix_free()
  {
    const std::string reason = matrix_free_refusal(*this);
    if (!reason.empty())
      throw std::invalid_argument("no matrix-free evaluation: " + reason);
    matrix_free_energy =
      std::make_unique<const MatrixFreeEnergy<dim>>(disc, energy_terms);
  }

  template <int dim>
  void
  IncrementalPotential<dim>::add_term(
    std::shared_ptr<const EnergyTerm<dim>> term)
  {
    AssertThrow(!matrix_free_energy,
                dealii::ExcMessage("a term added after use_matrix_free()"));
    energy_terms.push_back(std::move(term));
  }

  template <int dim>
  void
  IncrementalPotential<dim>::add_global_term(
    std::shared_ptr<const GlobalEnergyTerm<dim>> term)
  {
    AssertThrow(!matrix_free_energy,
                dealii::ExcMessage("a term added after use_matrix_free()"));
    global_terms.push_back(std::move(term));
  }

  template <int dim>
  std::vector<GlobalContribution>
  IncrementalPotential<dim>::evaluate_global_terms(
    const VectorType       &u,
    const EvaluationLevel   level,
    MatrixType             *hessian,
    const HessianProjection projection) const
  {
    std::optional<dealii::TimerOutput::Scope> scope;
    if (global_timer != nullptr && !global_terms.empty())
      scope.emplace(*global_timer, "surface contact");
    std::vector<GlobalContribution> contributions;
    for (const auto &term : global_terms)
      contributions.push_back(term->evaluate(u, level, projection));
    if (hessian == nullptr || global_terms.empty())
      return contributions;
    bool holds = true;
    for (const auto &c : contributions)
      holds = holds && pattern_holds(c, *hessian);
    if (dealii::Utilities::MPI::min(holds ? 1 : 0, disc.communicator()) == 1)
      return contributions;
    std::vector<typename GlobalEnergyTerm<dim>::Coupling> extra;
    for (const auto &term : global_terms)
      {
        const auto c = term->couplings(u);
        extra.insert(extra.end(), c.begin(), c.end());
      }
    disc.reinit_matrix(*hessian, extra);
    ++n_pattern_rebuilds;
    return contributions;
  }

  namespace
  {
    // Per-thread scratch of one evaluation pass.
    template <int dim>
    struct EvaluationScratch
    {
      EvaluationScratch(const Discretization<dim> &disc,
                        const dealii::UpdateFlags  flags)
        : fe_values(disc.mapping, disc.fe, disc.quadrature, flags)
        , local_u(disc.fe.n_dofs_per_cell())
        , term_scratch(disc.fe.n_dofs_per_cell())
        , F(disc.quadrature.size())
      {}
      EvaluationScratch(const EvaluationScratch &other)
        : fe_values(other.fe_values.get_mapping(),
                    other.fe_values.get_fe(),
                    other.fe_values.get_quadrature(),
                    other.fe_values.get_update_flags())
        , local_u(other.local_u.size())
        , term_scratch(other.term_scratch.size())
        , F(other.F.size())
      {}

      dealii::FEValues<dim>               fe_values;
      dealii::Vector<double>              local_u;
      dealii::Vector<double>              term_scratch;
      std::vector<dealii::Tensor<2, dim>> F;
    };

    template <int dim>
    using OwnedCellIterator = dealii::FilteredIterator<
      typename dealii::DoFHandler<dim>::active_cell_iterator>;

    template <int dim>
    OwnedCellIterator<dim>
    owned_cells_begin(const Discretization<dim> &disc)
    {
      return OwnedCellIterator<dim>(dealii::IteratorFilters::LocallyOwnedCell(),
                                    disc.dof_handler.begin_active());
    }

    template <int dim>
    OwnedCellIterator<dim>
    owned_cells_end(const Discretization<dim> &disc)
    {
      return OwnedCellIterator<dim>(dealii::IteratorFilters::LocallyOwnedCell(),
                                    disc.dof_handler.end());
    }

    // F = I + grad u at the quadrature points of the cell; returns min J.
    template <int dim>
    double
    deformation_gradients(const Discretization<dim>           &disc,
                          const dealii::FEValues<dim>         &fe_values,
                          const dealii::Vector<double>        &local_u,
                          std::vector<dealii::Tensor<2, dim>> &F)
    {
      double min_J = std::numeric_limits<double>::max();
      for (unsigned int q = 0; q < F.size(); ++q)
        {
          F[q] = dealii::unit_symmetric_tensor<dim>();
          for (unsigned int i = 0; i < local_u.size(); ++i)
            F[q][disc.dof_component[i]] +=
              local_u(i) * fe_values.shape_grad(i, q);
          min_J = std::min(min_J, dealii::determinant(F[q]));
        }
      return min_J;
    }

    // The cell's entries of a ghosted vector: straight from the storage
    // where the cell's local indices are known, else by global lookups.
    template <int dim, typename Iterator>
    void
    read_cell_values(const LocalAssemblyIndices<dim> &indices,
                     const Iterator                  &cell,
                     const VectorType                &ghosted,
                     const bool                       layout_fits,
                     dealii::Vector<double>          &local)
    {
      const int *entries =
        layout_fits ? indices.ghosted(cell->active_cell_index()) : nullptr;
      if (entries == nullptr)
        {
          cell->get_dof_values(ghosted, local);
          return;
        }
      const double *values = ghosted.trilinos_vector()[0];
      for (unsigned int i = 0; i < local.size(); ++i)
        local(i) = values[entries[i]];
    }

    // What the terms see of a cell, pointing into the thread's scratch.
    template <int dim, typename Iterator>
    CellData<dim>
    cell_data(const Discretization<dim> &disc,
              const Iterator            &cell,
              EvaluationScratch<dim>    &scratch,
              const HessianProjection    projection)
    {
      CellData<dim> data;
      data.cell          = cell;
      data.fe_values     = &scratch.fe_values;
      data.dof_component = &disc.dof_component;
      data.local_u       = &scratch.local_u;
      data.F             = &scratch.F;
      data.projection    = projection;
      data.scratch       = &scratch.term_scratch;
      return data;
    }

    // What one cell hands to the serial copier.
    struct EvaluationCopy
    {
      CellContribution                             local;
      std::vector<double>                          term_values;
      std::vector<dealii::types::global_dof_index> dof_indices;
      double                                       min_J   = 0.0;
      bool                                         skipped = true;
      unsigned int                                 cell_index = 0;
    };
  } // namespace

  namespace
  {
    // The worker of an evaluation: one cell's value, gradient and Hessian
    // from every term, into the thread's copy. Terms are shared and keep no
    // mutable state; what a thread writes is its scratch and its copy.
    template <int dim>
    struct CellPass
    {
      const Discretization<dim>                                 &disc;
      const LocalAssemblyIndices<dim>                           &indices;
      const VectorType                                          &ghosted_u;
      const std::vector<std::shared_ptr<const EnergyTerm<dim>>> &terms;
      const EvaluationLevel                                      level;
      const HessianProjection                                    projection;
      // Once a cell is infeasible E is +infinity: the rest is skipped.
      std::atomic<bool> infeasible{false};

      template <typename Iterator>
      void
      operator()(const Iterator         &cell,
                 EvaluationScratch<dim> &scratch,
                 EvaluationCopy         &copy)
      {
        copy.skipped = infeasible.load(std::memory_order_relaxed);
        if (copy.skipped)
          return;
        scratch.fe_values.reinit(cell);
        read_cell_values(indices, cell, ghosted_u, true, scratch.local_u);
        copy.min_J = deformation_gradients(disc, scratch.fe_values,
                                           scratch.local_u, scratch.F);
        const CellData<dim> data = cell_data(disc, cell, scratch, projection);
        reset(cell, copy);
        CellContribution &local = copy.local;
        for (unsigned int t = 0; t < terms.size(); ++t)
          {
            const double before = local.value;
            terms[t]->add_cell_contribution(data, level, local);
            copy.term_values[t] = local.value - before;
            if (!local.feasible)
              {
                infeasible = true;
                return;
              }
          }
      }

      // The copy, zeroed for this cell at this level.
      template <typename Iterator>
      void
      reset(const Iterator &cell, EvaluationCopy &copy) const
      {
        const unsigned int n_dofs = disc.fe.n_dofs_per_cell();
        CellContribution  &local  = copy.local;
        local.value               = 0.0;
        local.magnitude           = 0.0;
        local.feasible            = true;
        copy.cell_index           = cell->active_cell_index();
        if (level != EvaluationLevel::value)
          {
            local.gradient.reinit(n_dofs);
            cell->get_dof_indices(copy.dof_indices);
          }
        if (level == EvaluationLevel::hessian)
          local.hessian.reinit(n_dofs, n_dofs);
        copy.term_values.assign(terms.size(), 0.0);
      }
    };

    // The copier of an evaluation: adds each cell, serially and in cell
    // order, into this rank's sums and the global gradient and Hessian. A
    // rerun with the same threads gives the same bits, another thread count
    // the same numbers to round-off.
    template <int dim>
    struct RankSums
    {
      const Discretization<dim>       &disc;
      const LocalAssemblyIndices<dim> &indices;
      VectorType                      *gradient;
      MatrixType                      *hessian;
      PotentialValue                   result;
      double            min_J           = std::numeric_limits<double>::max();
      double           *gradient_values = nullptr;
      Epetra_CrsMatrix *hessian_storage = nullptr;
      // Its CSR arrays where the storage is one block (else csr_values null).
      int    *csr_offsets = nullptr;
      int    *csr_indices = nullptr;
      double *csr_values  = nullptr;

      void
      operator()(const EvaluationCopy &copy)
      {
        if (copy.skipped || !result.feasible)
          return;
        min_J = std::min(min_J, copy.min_J);
        if (!copy.local.feasible)
          {
            result.feasible = false;
            return;
          }
        result.value += copy.local.value;
        result.magnitude += copy.local.magnitude;
        for (unsigned int t = 0; t < result.term_values.size(); ++t)
          result.term_values[t] += copy.term_values[t];
        if (gradient == nullptr)
          return;
        if (const int *rows = indices.rows(copy.cell_index))
          add_to_storage(copy, rows);
        else if (hessian != nullptr)
          disc.homogeneous_constraints.distribute_local_to_global(
            copy.local.hessian, copy.local.gradient, copy.dof_indices,
            *hessian, *gradient);
        else
          disc.homogeneous_constraints.distribute_local_to_global(
            copy.local.gradient, copy.dof_indices, *gradient);
      }

      // No constraint and no other rank: straight into the storage.
      void
      add_to_storage(const EvaluationCopy &copy, const int *rows)
      {
        const unsigned int n_dofs = copy.local.gradient.size();
        for (unsigned int i = 0; i < n_dofs; ++i)
          gradient_values[rows[i]] += copy.local.gradient(i);
        if (hessian == nullptr)
          return;
        const int          *columns   = indices.columns(copy.cell_index);
        const std::uint8_t *positions = csr_values != nullptr ?
                                          indices.positions(copy.cell_index) :
                                          nullptr;
        for (unsigned int i = 0; i < n_dofs; ++i)
          {
            if (positions != nullptr &&
                add_row_in_place(copy.local.hessian, i, rows[i], columns,
                                 positions + i * n_dofs))
              continue;
            // Nonzero: an entry outside the sparsity, which Epetra would
            // drop; a matrix of another pattern is a bug.
            const int error = hessian_storage->SumIntoMyValues(
              rows[i], n_dofs, &copy.local.hessian(i, 0), columns);
            AssertThrow(error == 0, dealii::ExcInternalError());
          }
      }

      // Row i of the cell matrix added at its positions in the CSR storage
      // (LocalAssemblyIndices::positions), where every column there is the
      // expected one; false (nothing added) where one is not.
      bool
      add_row_in_place(const dealii::FullMatrix<double> &cell_matrix,
                       const unsigned int                i,
                       const int                         row,
                       const int                        *columns,
                       const std::uint8_t               *positions) const
      {
        const unsigned int n      = cell_matrix.n();
        const int          start  = csr_offsets[row];
        bool               expected = true;
        for (unsigned int j = 0; j < n; ++j)
          expected &= csr_indices[start + positions[j]] == columns[j];
        if (!expected)
          return false;
        double *values = csr_values + start;
        for (unsigned int j = 0; j < n; ++j)
          values[positions[j]] += cell_matrix(i, j);
        return true;
      }
    };

    // The sums over the ranks (collective: every rank takes part, feasible
    // or not); E is +infinity where any rank saw an infeasible cell.
    PotentialValue
    reduce_over_ranks(PotentialValue result, const double min_J, MPI_Comm comm)
    {
      result.feasible =
        dealii::Utilities::MPI::min(result.feasible ? 1 : 0, comm) == 1;
      result.min_J = dealii::Utilities::MPI::min(min_J, comm);
      if (!result.feasible)
        {
          result.value = std::numeric_limits<double>::infinity();
          return result;
        }
      result.value     = dealii::Utilities::MPI::sum(result.value, comm);
      result.magnitude = dealii::Utilities::MPI::sum(result.magnitude, comm);
      for (double &v : result.term_values)
        v = dealii::Utilities::MPI::sum(v, comm);
      return result;
    }
  } // namespace

  template <int dim>
  PotentialValue
  IncrementalPotential<dim>::evaluate(const VectorType     &u,
                                      const EvaluationLevel level,
                                      VectorType           *gradient,
                                      MatrixType           *hessian,
                                      const HessianProjection projection) const
  {
    const bool need_gradient = level != EvaluationLevel::value;
    const bool need_hessian  = level == EvaluationLevel::hessian;
    Assert(!need_gradient || gradient != nullptr, dealii::ExcInternalError());
    Assert(!need_hessian || hessian != nullptr, dealii::ExcInternalError());

    const auto global = evaluate_global_terms(
      u, level, need_hessian ? hessian : nullptr, projection);
    if (matrix_free_energy && !need_hessian)
      {
        const PotentialValue local =
          matrix_free_energy->evaluate(u, level, gradient);
        return add_global_terms(
          global, reduce_over_ranks(local, local.min_J, disc.communicator()),
          gradient, nullptr);
      }
    copy_ghosted(u, ghosted_u);
    local_indices.update_ghosted(disc, ghosted_u);
    if (need_gradient)
      *gradient = 0.0;
    if (need_hessian)
      *hessian = 0.0;

    CellPass<dim> cell_pass{
      disc, local_indices, ghosted_u, energy_terms, level, projection};
    RankSums<dim> sums{disc,
                       local_indices,
                       need_gradient ? gradient : nullptr,
                       need_hessian ? hessian : nullptr,
                       PotentialValue()};
    sums.result.term_values.assign(energy_terms.size(), 0.0);
    if (need_gradient)
      {
        local_indices.update(disc, need_hessian ? hessian : nullptr, *gradient);
        sums.gradient_values = gradient->trilinos_vector()[0];
      }
    if (need_hessian)
      // deal.II hands out only a const view; the values are ours to add to.
      {
        sums.hessian_storage =
          const_cast<Epetra_CrsMatrix *>(&hessian->trilinos_matrix());
        if (sums.hessian_storage->ExtractCrsDataPointers(
              sums.csr_offsets, sums.csr_indices, sums.csr_values) != 0)
          sums.csr_values = nullptr;
      }

    const auto flags = dealii::update_values | dealii::update_gradients |
                       dealii::update_JxW_values;
    EvaluationCopy copy_prototype;
    copy_prototype.dof_indices.resize(disc.fe.n_dofs_per_cell());
    dealii::WorkStream::run(
      owned_cells_begin(disc),
      owned_cells_end(disc),
      [&cell_pass](const auto &cell, auto &scratch, auto &copy) {
        cell_pass(cell, scratch, copy);
      },
      [&sums](const EvaluationCopy &copy) { sums(copy); },
      EvaluationScratch<dim>(disc, flags),
      copy_prototype);

    return add_global_terms(
      global, reduce_over_ranks(sums.result, sums.min_J, disc.communicator()),
      need_gradient ? gradient : nullptr, need_hessian ? hessian : nullptr);
  }

  template <int dim>
  PotentialValue
  IncrementalPotential<dim>::add_global_terms(
    const std::vector<GlobalContribution> &global,
    PotentialValue                          result,
    VectorType                             *gradient,
    MatrixType                             *hessian) const
  {
    bool global_feasible = true;
    for (const auto &c : global)
      global_feasible = global_feasible && c.feasible;
    if (gradient != nullptr && global_feasible)
      for (const auto &c : global)
        add_contribution(c, gradient, hessian);
    // Collective calls: every rank takes part, feasible or not.
    if (gradient != nullptr)
      gradient->compress(dealii::VectorOperation::add);
    if (hessian != nullptr)
      hessian->compress(dealii::VectorOperation::add);
    // The global terms' values are the same on every rank: added once.
    for (const auto &c : global)
      result.term_values.push_back(c.value);
    if (!result.feasible)
      return result;
    if (!global_feasible)
      {
        result.feasible = false;
        result.value    = std::numeric_limits<double>::infinity();
        return result;
      }
    for (const auto &c : global)
      {
        result.value += c.value;
        result.magnitude += c.magnitude;
      }
    return result;
  }

  template <int dim>
  double
  IncrementalPotential<dim>::max_feasible_step(const VectorType &u,
                                               const VectorType &dx,
                                               const double      limit) const
  {
    // The same terms on every rank: all return here, or none.
    double global_step = std::numeric_limits<double>::infinity();
    {
      std::optional<dealii::TimerOutput::Scope> scope;
      if (global_timer != nullptr && !global_terms.empty())
        scope.emplace(*global_timer, "surface contact");
      for (const auto &term : global_terms)
        global_step =
          std::min(global_step, term->max_feasible_step(u, dx, limit));
    }
    if (std::none_of(energy_terms.begin(), energy_terms.end(),
                     [](const auto &term) { return term->restricts_steps(); }))
      return global_step;
    if (matrix_free_energy)
      return std::min(global_step,
                      dealii::Utilities::MPI::min(
                        matrix_free_energy->max_feasible_step(u, dx, limit),
                        disc.communicator()));
    copy_ghosted(u, ghosted_u);
    copy_ghosted(dx, ghosted_dx);
    local_indices.update_ghosted(disc, ghosted_u);
    const bool dx_fits = local_indices.fits_ghosted(ghosted_dx);
    const unsigned int n_dofs = disc.fe.n_dofs_per_cell();
    const unsigned int n_q    = disc.quadrature.size();

    struct StepScratch
    {
      EvaluationScratch<dim>              base;
      dealii::Vector<double>              local_dx;
      std::vector<dealii::Tensor<2, dim>> dF;
    };
    const auto worker = [&](const auto &cell, StepScratch &scratch,
                            double &cell_step) {
      auto &fe_values = scratch.base.fe_values;
      fe_values.reinit(cell);
      read_cell_values(local_indices, cell, ghosted_u, true, scratch.base.local_u);
      read_cell_values(local_indices, cell, ghosted_dx, dx_fits, scratch.local_dx);
      deformation_gradients(disc, fe_values, scratch.base.local_u,
                            scratch.base.F);
      for (unsigned int q = 0; q < n_q; ++q)
        {
          scratch.dF[q] = 0;
          for (unsigned int i = 0; i < n_dofs; ++i)
            scratch.dF[q][disc.dof_component[i]] +=
              scratch.local_dx(i) * fe_values.shape_grad(i, q);
        }
      CellData<dim> data =
        cell_data(disc, cell, scratch.base, HessianProjection::none);
      data.local_dx      = &scratch.local_dx;
      cell_step          = std::numeric_limits<double>::infinity();
      for (const auto &term : energy_terms)
        cell_step =
          std::min(cell_step, term->max_feasible_step(data, scratch.dF, limit));
    };
    double     step   = std::numeric_limits<double>::infinity();
    const auto copier = [&](const double &cell_step) {
      step = std::min(step, cell_step);
    };
    dealii::WorkStream::run(
      owned_cells_begin(disc), owned_cells_end(disc),
      worker, copier,
      StepScratch{EvaluationScratch<dim>(disc, dealii::update_gradients),
                  dealii::Vector<double>(n_dofs),
                  std::vector<dealii::Tensor<2, dim>>(n_q)},
      std::numeric_limits<double>::infinity());
    return std::min(global_step,
                    dealii::Utilities::MPI::min(step, disc.communicator()));
  }

  template class IncrementalPotential<2>;
  template class IncrementalPotential<3>;
} // namespace vbe
