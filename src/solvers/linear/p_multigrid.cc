#include <vbe/solvers/linear/amg.h>
#include <vbe/solvers/linear/p_multigrid.h>

#include <Epetra_MultiVector.h>
#include <Epetra_Vector.h>

namespace vbe
{
  void
  PMultigridPreconditioner::initialize(const MatrixType             &matrix_,
                                       const LinearCoarseLevel      &coarse_,
                                       const LinearSolverParameters &parameters)
  {
    matrix = &matrix_;
    coarse = &coarse_;

    MatrixType fine_times_prolongation;
    matrix->mmult(fine_times_prolongation, coarse->prolongation);
    coarse->prolongation.Tmmult(coarse_matrix, fine_times_prolongation);
    LinearSolverParameters coarse_parameters = parameters;
    coarse_parameters.amg_smoother_sweeps    = parameters.pmg_coarse_sweeps;
    initialize_amg(coarse_amg, coarse_matrix, coarse->rigid_body_modes,
                   coarse_parameters, coarse_null_space);

    // Jacobi-preconditioned Chebyshev: the inverse diagonal of H.
    auto        inverse_diagonal = std::make_shared<InverseDiagonal>();
    VectorType &d                = inverse_diagonal->values;
    d.reinit(matrix->locally_owned_range_indices(),
             matrix->get_mpi_communicator());
    Epetra_Vector diagonal(::View, d.trilinos_vector(), 0);
    matrix->trilinos_matrix().ExtractDiagonalCopy(diagonal);
    diagonal.Reciprocal(diagonal);

    Smoother::AdditionalData data;
    data.degree          = parameters.pmg_smoother_degree;
    data.smoothing_range = parameters.pmg_smoothing_range;
    data.preconditioner  = inverse_diagonal;
    // Enough Lanczos steps for a reliable lambda_max of D^-1 H: the
    // smoother is only as good as that estimate.
    data.eig_cg_n_iterations = 12;
    smoother.initialize(*matrix, data);

    residual.reinit(d);
    correction.reinit(d);
    coarse_residual.reinit(coarse->owned_dofs, matrix->get_mpi_communicator());
    coarse_correction.reinit(coarse_residual);
    coarse_cycles = parameters.pmg_coarse_cycles;
    for (auto &v : coarse_scratch)
      v.reinit(coarse_residual);
  }

  void
  PMultigridPreconditioner::vmult(VectorType &x, const VectorType &b) const
  {
    smoother.vmult(x, b);
    matrix->vmult(residual, x);
    residual.sadd(-1.0, 1.0, b);
    coarse->prolongation.Tvmult(coarse_residual, residual);
    apply_amg_cycles(coarse_amg, coarse_matrix, coarse_cycles,
                     coarse_correction, coarse_residual, coarse_scratch[0],
                     coarse_scratch[1]);
    coarse->prolongation.vmult(correction, coarse_correction);
    x += correction;
    smoother.step(x, b);
  }
} // namespace vbe
