#pragma once

#include <vbe/fem/discretization.h>
#include <vbe/solvers/linear/matrix_identity.h>

#include <memory>
#include <string>
#include <vector>

class Epetra_Import;
class Epetra_Map;
class Epetra_Vector;

namespace vbe
{
  /** How MUMPS may factorize a symmetric matrix. */
  enum class SymmetricMatrixKind
  {
    indefinite,        // LDL^T with 2x2 pivoting (MUMPS SYM = 2)
    positive_definite, // LDL^T without pivoting (MUMPS SYM = 1)
  };

  /** The fill-reducing ordering of MUMPS' analysis. */
  enum class MumpsOrdering
  {
    metis, // METIS nested dissection, computed by vbe (ICNTL(7) = 1)
    pord,  // MUMPS' own nested multisection (ICNTL(7) = 4)
    amd,   // approximate minimum degree (ICNTL(7) = 0)
  };

  /** What one MUMPS factorization found. */
  struct MumpsFactorizationReport
  {
    bool         success = false;
    std::string  message;
    int          negative_pivots = 0; // INFOG(12): the inertia of H
    std::string  ordering;            // the fill-reducing ordering used
  };

  /**
   * @brief MUMPS on the symmetric Newton matrix, called directly.
   *
   * Amesos hands MUMPS the full matrix as unsymmetric; this class gives it
   * the upper triangle of the owned rows of each rank (distributed
   * assembled input), so MUMPS factorizes LDL^T: half the flops and memory
   * of LU. The analysis (with a METIS nested-dissection pivot order
   * computed here, see metis_pivot_order()) runs once per sparsity
   * and is reused by every numerical factorization while the matrix
   * object is the same. The right-hand side is gathered on rank 0 (MUMPS'
   * centralized dense right-hand side) and the solution scattered back.
   */
  class MumpsSolver
  {
  public:
    explicit MumpsSolver(SymmetricMatrixKind kind,
                         MumpsOrdering       ordering = MumpsOrdering::metis);
    ~MumpsSolver();
    MumpsSolver(const MumpsSolver &) = delete;
    MumpsSolver &
    operator=(const MumpsSolver &) = delete;

    /** Factorizes @p matrix; analyses it first if its sparsity is new. */
    MumpsFactorizationReport
    factorize(const MatrixType &matrix);

    /** x = A^{-1} b with the last factorization. */
    bool
    solve(VectorType &x, const VectorType &b, std::string &message);

  private:
    /** The upper-triangle pattern of the owned rows, 1-based global. */
    void
    extract_pattern(const MatrixType &matrix);
    /** The values of that pattern from @p matrix, in the same order. */
    void
    extract_values(const MatrixType &matrix);
    /**
     * A fresh MUMPS instance for @p matrix: its controls, pattern, pivot
     * order and symbolic analysis, and the maps to and from rank 0. False
     * (and @p message) on an error.
     */
    bool
    analyse(const MatrixType &matrix, std::string &message);
    /** Runs MUMPS job @p job; false (and @p message) on an error. */
    bool
    run_job(int job, std::string &message);

    struct Instance;
    std::unique_ptr<Instance>      mumps;
    SymmetricMatrixKind            kind;
    MumpsOrdering                  ordering;
    bool                           initialized = false; // job -1 ran
    MatrixIdentity                 analysed; // what the analysis is of
    std::vector<int>               rows, columns;
    std::vector<double>            values;
    std::vector<int>               pivot_order; // METIS', on rank 0
    // Where each kept entry sits in the local CSR storage, so that a new
    // factorization copies values without re-deciding the triangle.
    std::vector<int>               local_row_of_entry, position_in_row;
    std::unique_ptr<Epetra_Map>    root_map;
    std::unique_ptr<Epetra_Import> to_root;
    std::unique_ptr<Epetra_Vector> root_vector;
  };
} // namespace vbe
