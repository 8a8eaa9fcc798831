#pragma once

#include <vbe/energy/incremental_potential.h>
#include <vbe/energy/matrix_free_loops.h>
#include <vbe/material/material.h>

#include <deal.II/base/vectorization.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/la_parallel_vector.h>
#include <deal.II/matrix_free/matrix_free.h>

#include <map>
#include <memory>
#include <string>
#include <vector>

namespace vbe
{
  template <int dim>
  class ElasticTerm;
  template <int dim>
  class InertiaTerm;

  /**
   * @brief H(u) v without a matrix, for Q_p (p >= 1) on hexahedra: the
   * elastic tangent and the consistent mass of the potential's terms,
   * applied cell by cell with sum factorization (FEEvaluation).
   *
   * linearize(u) evaluates the material tangent dP/dF at every quadrature
   * point and keeps what the product needs, which then calls no material:
   * the CompactTangent (G, a, b, c: 12 numbers in 3D) where every model
   * has one and nothing is projected, otherwise the upper triangle of the
   * symmetric dim^2 x dim^2 matrix (45 numbers in 3D), projected there
   * where asked, so that every material works. The mass term keeps rho
   * per cell (tangent_cache.h).
   *
   * The same cached points serve a hierarchy of degrees p, ..., 1 (the
   * degree halved each level) on one MatrixFree object with one DoFHandler
   * per degree: the levels' cell batches are the same, so the coarse
   * levels are the fine tangent rediscretized, which the p-multigrid
   * (MatrixFreeMultigrid) smooths on. Level 0 is Q1, the last level the
   * discretization's own space. Constrained rows are identity rows (the
   * assembled Hessian's are too, up to their diagonal value).
   */
  template <int dim>
  class MatrixFreeHessian
  {
  public:
    /**
     * Why @p potential's Hessian cannot be applied matrix-free with
     * @p projection (element projection, or what matrix_free_refusal()
     * says of the terms and cells: contact pairs, simplices, lumped mass,
     * a term other than elasticity, inertia and linear loads), or "" if
     * it can.
     */
    static std::string
    unsupported_reason(const IncrementalPotential<dim> &potential,
                       HessianProjection                projection);

    /** The levels of @p potential's discretization (only its own degree
     * if @p own_degree_only: where coarser meshes take the lower degrees);
     * throws if unsupported_reason() is not empty for
     * HessianProjection::none. */
    explicit MatrixFreeHessian(const IncrementalPotential<dim> &potential,
                               bool own_degree_only = false);

    /**
     * The tangent on @p coarse_mesh, a coarser mesh of the hierarchy
     * @p fine's mesh was refined from (a geometric multigrid level): at
     * @p fine's finest degree, and if @p coarsest at each halved degree
     * down to Q1 too; @p fine's materials and density, straight-sided
     * cells, as many Gauss points as @p fine, and zero values on the faces
     * of every boundary id and component that @p fine's constraints clamp
     * on all faces of that id. linearize_level() gives it the tangent at a
     * displacement interpolated to it. Collective.
     */
    MatrixFreeHessian(const MatrixFreeHessian<dim>                     &fine,
                      std::shared_ptr<const dealii::Triangulation<dim>> coarse_mesh,
                      bool                                              coarsest);
    ~MatrixFreeHessian();

    /** Caches the tangent at the owned vector @p u, projected at each
     * quadrature point if @p projection says so. */
    void
    linearize(const VectorType &u, HessianProjection projection);

    /** The same with @p u a vector of the last level here
     * (initialize_vector). */
    void
    linearize_level(const LevelVector &u, HessianProjection projection);

    /** Frees the cached tangent until the next linearize(): between
     * Newton solves it is most of what the operator holds. */
    void
    release_tangent();

    /** H + @p w M from the next product on (the regularized fallback). */
    void
    set_mass_shift(double w)
    {
      mass_shift = w;
    }

    unsigned int
    n_levels() const
    {
      return level_degrees.size();
    }

    unsigned int
    degree(const unsigned int level) const
    {
      return level_degrees[level];
    }

    /** dst = H src on @p level (src's ghosts are updated here). */
    void
    vmult(unsigned int level, LevelVector &dst, const LevelVector &src) const;

    /** dst += H src on @p level. */
    void
    vmult_add(unsigned int level, LevelVector &dst, const LevelVector &src) const;

    /** The diagonal of H on @p level (1 on constrained rows). */
    void
    compute_diagonal(unsigned int level, LevelVector &diagonal) const;

    /** H on @p level as a Trilinos matrix (for ML on the coarsest level);
     * reinitializes @p matrix with the level's sparsity. */
    void
    assemble(unsigned int level, MatrixType &matrix) const;

    /** A vector of @p level's partition (owned + ghosts), zeroed. */
    void
    initialize_vector(unsigned int level, LevelVector &v) const;

    const dealii::DoFHandler<dim> &
    dof_handler(unsigned int level) const;

    const dealii::AffineConstraints<double> &
    constraints(unsigned int level) const;

    /** Rigid-body modes of @p level's space (ML's near-null space). */
    std::vector<VectorType>
    rigid_body_modes(unsigned int level) const;

    const Discretization<dim> &
    discretization() const
    {
      return disc;
    }

    /** Bytes of the cached quadrature-point data. */
    std::size_t
    cache_bytes() const;

    /** Bytes of the MatrixFree object (index and mapping data). */
    std::size_t
    matrix_free_bytes() const;

    /** The doubles kept per quadrature point for the tangent: a
     * CompactTangent's, or the upper triangle of the full tangent. */
    static constexpr unsigned int n_compact_entries = dim * dim + 3;
    static constexpr unsigned int n_tangent_entries =
      dim * dim * (dim * dim + 1) / 2;

    /** Whether the last linearize() kept the compact tangent. */
    bool
    compact_tangent() const
    {
      return compact;
    }

    unsigned int
    entries_per_point() const
    {
      return compact ? n_compact_entries : n_tangent_entries;
    }

    /** What one cell batch's kernels need: the cache and the scalars. */
    struct PointData;

  private:
    PointData
    point_data(unsigned int batch) const;

    /** dst = H src, or dst += H src if @p add. */
    void
    apply(unsigned int level, LevelVector &dst, const LevelVector &src,
          bool add) const;

    /** The MatrixFree object of the levels' dof handlers and constraints. */
    void
    reinit_matrix_free(const dealii::Quadrature<1> &quadrature_1d);

    /** Caches the tangent at ghosted_u (ghosts updated). */
    void
    linearize_ghosted(HessianProjection projection);

    const dealii::MatrixFree<dim, double> &
    matrix_free_data() const
    {
      return *matrix_free;
    }

    /** Calls @p kernel with the FEEvaluation of @p level's degree. */
    template <typename Kernel>
    void
    with_evaluator(unsigned int level, const Kernel &kernel) const;

    const Discretization<dim>                      &disc;
    // A coarser mesh of the hierarchy (null: the discretization's own),
    // and its straight-sided mapping.
    std::shared_ptr<const dealii::Triangulation<dim>> coarse_mesh;
    std::unique_ptr<const dealii::Mapping<dim>>     coarse_mapping;
    const dealii::Mapping<dim>                     *mapping = nullptr;
    std::map<dealii::types::material_id, std::shared_ptr<const Material<dim>>>
                                                    materials;
    std::shared_ptr<const InertiaTerm<dim>>         inertia;
    std::vector<unsigned int>                       level_degrees;
    std::vector<std::unique_ptr<dealii::FESystem<dim>>> level_fe;
    std::vector<std::unique_ptr<dealii::DoFHandler<dim>>> level_dofs;
    std::vector<dealii::AffineConstraints<double>>  level_constraints;
    unsigned int                                    n_q_points_1d = 0;
    // The discretization's shared MatrixFree object where the levels are
    // its own space alone, else one of the levels' dof handlers.
    std::shared_ptr<const dealii::MatrixFree<dim, double>> matrix_free;
    // Per cell batch and quadrature point: entries_per_point() numbers of
    // the tangent; per cell batch: the density (1 without inertia: the
    // mass of the H + w M fallback).
    bool                                            compact = false;
    std::vector<dealii::VectorizedArray<double>>    tangent;
    std::vector<dealii::VectorizedArray<double>>    density;
    double                                          mass_shift = 0.0;
    mutable LevelVector                             ghosted_u;
  };
} // namespace vbe
