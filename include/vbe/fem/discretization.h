#pragma once

#include <vbe/fem/curved_coarse_cells.h>
#include <vbe/fem/discretization_settings.h>

#include <deal.II/base/index_set.h>
#include <deal.II/base/quadrature.h>
#include <deal.II/base/vectorization.h>
#include <deal.II/distributed/tria_base.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/mapping.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_sparsity_pattern.h>
#include <deal.II/lac/trilinos_vector.h>

#include <memory>
#include <vector>

namespace dealii
{
  template <int, typename, typename>
  class MatrixFree;
} // namespace dealii

namespace vbe
{
  using VectorType = dealii::TrilinosWrappers::MPI::Vector;
  using MatrixType = dealii::TrilinosWrappers::SparseMatrix;

  /**
   * @brief Mesh, finite element, dofs, constraints and sparsity of a scene.
   *
   * The unknown is the displacement u = x - X in FE_Q(p)^dim with QGauss
   * and MappingQ1 on a p4est-distributed mesh of quadrilaterals/hexahedra
   * (MappingQ(p) where the mesh has curved manifolds: Discretization/Geometry),
   * or in FE_SimplexP(p)^dim with QGaussSimplex and an affine MappingFE on
   * a fully distributed mesh of triangles/tetrahedra (p4est holds
   * hypercubes only). Everything above this class sees FiniteElement,
   * Quadrature and Mapping only. Clamped and prescribed boundaries are
   * Dirichlet constraints: iterates carry the boundary values
   * (apply_boundary_values) and updates satisfy the homogeneous constraints.
   */
  template <int dim>
  class Discretization
  {
  public:
    Discretization(const DiscretizationSettings &settings,
                   MPI_Comm                      communicator);

    MPI_Comm
    communicator() const
    {
      return mpi_communicator;
    }

    /** An owned (non-ghosted) vector of the dof partition, zeroed. */
    void
    reinit_vector(VectorType &v) const;
    /** A ghosted vector (owned + locally relevant), read-only use. All of
     * them share one Epetra map (its index list, hash table and
     * directory: about three times the vector's values otherwise). */
    void
    reinit_ghosted_vector(VectorType &v) const;
    /** A matrix with the sparsity of the system (constraints condensed);
     * the cells' pattern is made on the first call (collective), so a run
     * that assembles no matrix (matrix-free Newton) never holds it. */
    void
    reinit_matrix(MatrixType &m) const;
    /**
     * The cells' couplings and @p extra (row, column) pairs, each row owned
     * by this rank: the pattern of a Hessian with terms that couple dofs of
     * different cells (contact between surface primitives). A new matrix
     * structure: a solver that kept a factorization or a hierarchy of the
     * old one must start over.
     */
    void
    reinit_matrix(
      MatrixType &m,
      const std::vector<std::pair<dealii::types::global_dof_index,
                                  dealii::types::global_dof_index>> &extra) const;

    /** Sets the constrained entries of @p u to the boundary values at @p t. */
    void
    apply_boundary_values(double time, VectorType &u) const;

    /** Interpolates dim expressions of (x[, y[, z]]) into @p u. */
    void
    interpolate(const std::string &expressions, VectorType &u) const;

    /**
     * Translations and infinitesimal rotations of each body about its own
     * centre, as owned vectors: the near-null space of elasticity for AMG
     * (make_rigid_body_modes).
     */
    std::vector<VectorType>
    rigid_body_modes() const;

    /**
     * The MatrixFree object of dof_handler and homogeneous_constraints with
     * the quadrature's 1D rule (values, gradients and JxW): one per
     * discretization, shared by the matrix-free energy, mass and Hessian;
     * made on the first call (collective). Hexahedra only.
     */
    std::shared_ptr<
      const dealii::MatrixFree<dim, double, dealii::VectorizedArray<double>>>
    matrix_free() const;

    /** Volume (area in 2D) of the reference body as the cells' mapping and
     * quadrature integrate it: what the mass matrix sees (collective). */
    double
    reference_volume() const;

    /** Diagonal of the bounding box of the reference mesh. */
    double
    body_size() const
    {
      return size_of_body;
    }

    /** Polynomial degree of the mapping: 1 for straight-sided cells, the
     * element's degree where they follow curved manifolds. */
    unsigned int
    mapping_degree() const
    {
      return degree_of_mapping;
    }

    /** Whether the cells are triangles/tetrahedra. */
    bool
    is_simplex() const
    {
      return simplex;
    }

  private:
    // Owners of what the public references below name: declared first, so
    // that they exist when the references are bound.
    bool                                                     simplex = false;
    CurvedCoarseCells<dim> curved_cells; // of a second-order gmsh mesh
    std::unique_ptr<dealii::parallel::DistributedTriangulationBase<dim>>
                                                  triangulation_storage;
    std::unique_ptr<const dealii::FESystem<dim>>  fe_storage;
    std::unique_ptr<const dealii::Mapping<dim>>   mapping_storage;

  public:
    dealii::parallel::DistributedTriangulationBase<dim> &triangulation;
    const dealii::FESystem<dim>                         &fe;
    const dealii::Quadrature<dim>                        quadrature;
    /** On boundary faces: what surface loads integrate with. */
    const dealii::Quadrature<dim - 1>                    face_quadrature;
    const dealii::Mapping<dim>                          &mapping;
    dealii::DoFHandler<dim>                              dof_handler;
    dealii::IndexSet                                  owned_dofs;
    dealii::IndexSet                                  relevant_dofs;
    /** Hanging nodes and zero values on clamped and prescribed boundaries. */
    dealii::AffineConstraints<double> homogeneous_constraints;
    /** Component of each cell dof (FE_Q^dim is primitive). */
    std::vector<unsigned int> dof_component;

  private:
    MPI_Comm                          mpi_communicator;
    BoundaryParameters                boundary; // the Dirichlet boundaries
    double                            size_of_body = 1.0;
    unsigned int                      degree_of_mapping = 1;
    mutable std::unique_ptr<dealii::TrilinosWrappers::SparsityPattern>
      sparsity; // of the cells, see cells_pattern()
    mutable std::shared_ptr<
      const dealii::MatrixFree<dim, double, dealii::VectorizedArray<double>>>
      shared_matrix_free; // see matrix_free()
    // Whose maps every vector of reinit_vector and reinit_ghosted_vector
    // shares (Epetra maps are reference counted).
    VectorType owned_layout, ghosted_layout;

    /** The cells' couplings, made on the first call. */
    const dealii::TrilinosWrappers::SparsityPattern &
    cells_pattern() const;

    void
    make_pattern(
      const std::vector<std::pair<dealii::types::global_dof_index,
                                  dealii::types::global_dof_index>> &extra,
      dealii::TrilinosWrappers::SparsityPattern &pattern) const;
  };
} // namespace vbe
