#include <vbe/solvers/linear/amg.h>

#include <Epetra_MultiVector.h>
#include <Teuchos_ParameterList.hpp>

namespace vbe
{
  void
  initialize_amg(dealii::TrilinosWrappers::PreconditionAMG &amg,
                 const MatrixType                          &matrix,
                 const std::vector<VectorType>             &rigid_body_modes,
                 const LinearSolverParameters              &parameters,
                 std::unique_ptr<Epetra_MultiVector>       &null_space)
  {
    dealii::TrilinosWrappers::PreconditionAMG::AdditionalData data;
    data.elliptic              = true;
    data.higher_order_elements = true;
    data.smoother_sweeps       = parameters.amg_smoother_sweeps;
    data.aggregation_threshold = parameters.amg_aggregation_threshold;
    data.smoother_type         = parameters.amg_smoother_type.c_str();
    Teuchos::ParameterList              ml;
    std::unique_ptr<Epetra_MultiVector> constant_modes;
    data.set_parameters(ml, constant_modes, matrix);
    if (!rigid_body_modes.empty())
      {
        // ML coarsens with the rigid-body modes (translations and
        // rotations) as the near-null space of elasticity.
        const auto &map = matrix.trilinos_matrix().RowMap();
        null_space =
          std::make_unique<Epetra_MultiVector>(map, rigid_body_modes.size());
        for (unsigned int m = 0; m < rigid_body_modes.size(); ++m)
          for (int i = 0; i < map.NumMyElements(); ++i)
            (*null_space)[m][i] = rigid_body_modes[m].trilinos_vector()[0][i];
        ml.set("null space: type", "pre-computed");
        ml.set("null space: dimension",
               static_cast<int>(rigid_body_modes.size()));
        ml.set("null space: vectors", null_space->Values());
      }
    amg.initialize(matrix, ml);
  }

  void
  apply_amg_cycles(const dealii::TrilinosWrappers::PreconditionAMG &amg,
                   const MatrixType                                &matrix,
                   const unsigned int                               cycles,
                   VectorType                                      &x,
                   const VectorType                                &b,
                   VectorType                                      &residual,
                   VectorType                                      &correction)
  {
    amg.vmult(x, b);
    for (unsigned int k = 1; k < cycles; ++k)
      {
        matrix.vmult(residual, x);
        residual.sadd(-1.0, 1.0, b);
        amg.vmult(correction, residual);
        x += correction;
      }
  }
} // namespace vbe
