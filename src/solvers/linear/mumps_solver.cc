#include <vbe/solvers/linear/mumps_solver.h>

#include <Epetra_CrsMatrix.h>
#include <Epetra_Import.h>
#include <Epetra_Map.h>
#include <Epetra_MpiComm.h>
#include <Epetra_Vector.h>
#include <dmumps_c.h>
#include <metis.h>
#include <mpi.h>

#include <cmath>
#include <numeric>

namespace vbe
{
  namespace
  {
    // MUMPS documents its controls 1-based.
    int &
    icntl(DMUMPS_STRUC_C &id, const int i)
    {
      return id.icntl[i - 1];
    }

    int
    infog(const DMUMPS_STRUC_C &id, const int i)
    {
      return id.infog[i - 1];
    }

    std::string
    ordering_name(const int code)
    {
      switch (code)
        {
          case 0:
            return "AMD";
          case 1:
            return "METIS (given)";
          case 2:
            return "AMF";
          case 3:
            return "SCOTCH";
          case 4:
            return "PORD";
          case 5:
            return "METIS";
          case 6:
            return "QAMD";
          default:
            return "ordering " + std::to_string(code);
        }
    }

    /**
     * METIS nested dissection of the graph of the symmetric matrix whose
     * upper triangle is (@p rows, @p columns) (1-based, distributed): on
     * rank 0 @p position of each variable in the pivot order (MUMPS'
     * PERM_IN, 1-based), elsewhere empty. False on every rank if METIS
     * fails.
     * Debian's libmumps is built without METIS (ICNTL(7) = 5 falls back to
     * PORD), so the ordering is computed here and handed over as a user
     * ordering (ICNTL(7) = 1).
     */
    bool
    metis_pivot_order(const std::vector<int> &rows,
                      const std::vector<int> &columns,
                      const int               n,
                      const MPI_Comm          comm,
                      std::vector<int>       &position)
    {
      int rank = 0, n_ranks = 1;
      MPI_Comm_rank(comm, &rank);
      MPI_Comm_size(comm, &n_ranks);
      const int        local = static_cast<int>(rows.size());
      std::vector<int> counts(n_ranks), offsets(n_ranks + 1, 0);
      MPI_Gather(&local, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, comm);
      std::partial_sum(counts.begin(), counts.end(), offsets.begin() + 1);
      std::vector<int> all_rows(rank == 0 ? offsets.back() : 0),
        all_columns(all_rows.size());
      MPI_Gatherv(rows.data(), local, MPI_INT, all_rows.data(), counts.data(),
                  offsets.data(), MPI_INT, 0, comm);
      MPI_Gatherv(columns.data(), local, MPI_INT, all_columns.data(),
                  counts.data(), offsets.data(), MPI_INT, 0, comm);

      int ok = 1;
      position.clear();
      if (rank == 0)
        {
          // The graph: both triangles, no diagonal, 0-based CSR.
          std::vector<idx_t> start(n + 1, 0);
          for (std::size_t e = 0; e < all_rows.size(); ++e)
            if (all_rows[e] != all_columns[e])
              {
                ++start[all_rows[e]];
                ++start[all_columns[e]];
              }
          std::partial_sum(start.begin(), start.end(), start.begin());
          std::vector<idx_t> next(start.begin(), start.end() - 1),
            neighbours(start.back());
          for (std::size_t e = 0; e < all_rows.size(); ++e)
            if (all_rows[e] != all_columns[e])
              {
                const int r = all_rows[e] - 1, c = all_columns[e] - 1;
                neighbours[next[r]++] = c;
                neighbours[next[c]++] = r;
              }
          idx_t              vertices = n;
          std::vector<idx_t> permutation(n), inverse(n);
          ok = METIS_NodeND(&vertices, start.data(), neighbours.data(),
                            nullptr, nullptr, permutation.data(),
                            inverse.data()) == METIS_OK;
          // inverse[i]: where variable i goes (METIS 5 manual, NodeND).
          if (ok)
            {
              position.resize(n);
              for (int i = 0; i < n; ++i)
                position[i] = inverse[i] + 1;
            }
        }
      MPI_Bcast(&ok, 1, MPI_INT, 0, comm);
      return ok;
    }

    constexpr int job_initialize = -1, job_finalize = -2, job_analyse = 1,
                  job_factorize = 2, job_solve = 3;
  } // namespace

  struct MumpsSolver::Instance
  {
    DMUMPS_STRUC_C id{};
  };

  MumpsSolver::MumpsSolver(const SymmetricMatrixKind kind_,
                           const MumpsOrdering       ordering_)
    : mumps(std::make_unique<Instance>())
    , kind(kind_)
    , ordering(ordering_)
  {}

  MumpsSolver::~MumpsSolver()
  {
    if (initialized)
      {
        std::string ignored;
        run_job(job_finalize, ignored);
      }
  }

  bool
  MumpsSolver::run_job(const int job, std::string &message)
  {
    DMUMPS_STRUC_C &id = mumps->id;
    id.job             = job;
    dmumps_c(&id);
    initialized = job != job_finalize;
    if (job == job_finalize)
      return true;
    if (infog(id, 1) < 0)
      {
        const int code = infog(id, 1);
        message = "MUMPS error INFOG(1) = " + std::to_string(code) +
                  " (INFOG(2) = " + std::to_string(infog(id, 2)) + ")";
        if (code == -10)
          message += ": numerically singular matrix";
        else if (code == -8 || code == -9 || code == -13 || code == -19)
          message += ": out of working memory";
        return false;
      }
    return true;
  }

  void
  MumpsSolver::extract_pattern(const MatrixType &matrix)
  {
    const Epetra_CrsMatrix &A    = matrix.trilinos_matrix();
    const int               base = A.RowMap().IndexBase();
    rows.clear();
    columns.clear();
    local_row_of_entry.clear();
    position_in_row.clear();
    for (int r = 0; r < A.NumMyRows(); ++r)
      {
        int     n = 0;
        double *v = nullptr;
        int    *c = nullptr;
        A.ExtractMyRowView(r, n, v, c);
        const int row = A.RowMap().GID(r);
        for (int k = 0; k < n; ++k)
          {
            const int column = A.ColMap().GID(c[k]);
            // The upper triangle: MUMPS reads a symmetric matrix from one
            // triangle and would add an entry given twice.
            if (column < row)
              continue;
            rows.push_back(row - base + 1);
            columns.push_back(column - base + 1);
            local_row_of_entry.push_back(r);
            position_in_row.push_back(k);
          }
      }
    values.resize(rows.size());
  }

  void
  MumpsSolver::extract_values(const MatrixType &matrix)
  {
    const Epetra_CrsMatrix &A            = matrix.trilinos_matrix();
    int                     current_row  = -1;
    double                 *row_values   = nullptr;
    for (std::size_t e = 0; e < values.size(); ++e)
      {
        if (local_row_of_entry[e] != current_row)
          {
            current_row = local_row_of_entry[e];
            int  n      = 0;
            int *c      = nullptr;
            A.ExtractMyRowView(current_row, n, row_values, c);
          }
        values[e] = row_values[position_in_row[e]];
      }
  }

  bool
  MumpsSolver::analyse(const MatrixType &matrix, std::string &message)
  {
    DMUMPS_STRUC_C &id = mumps->id;
    if (initialized)
      run_job(job_finalize, message);
    analysed.forget();
    const auto &comm = dynamic_cast<const Epetra_MpiComm &>(
      matrix.trilinos_matrix().Comm());
    id              = DMUMPS_STRUC_C{};
    id.comm_fortran = static_cast<int>(MPI_Comm_c2f(comm.Comm()));
    id.par          = 1; // rank 0 works too
    id.sym = kind == SymmetricMatrixKind::positive_definite ? 1 : 2;
    if (!run_job(job_initialize, message))
      return false;
    icntl(id, 1)  = -1; // no error, diagnostic or statistics output
    icntl(id, 2)  = -1;
    icntl(id, 3)  = -1;
    icntl(id, 4)  = 0;
    icntl(id, 5)  = 0;  // assembled matrix
    icntl(id, 18) = 3;  // distributed: each rank gives its own rows
    icntl(id, 20) = 0;  // dense right-hand side on rank 0
    icntl(id, 21) = 0;  // solution on rank 0
    icntl(id, 24) = 1;  // detect null pivots: a singular H is an error
    // Sequential analysis. METIS nested dissection is computed here
    // (see metis_pivot_order()); PORD, MUMPS' own nested multisection,
    // if METIS fails (doc/solvers.md).
    icntl(id, 28) = 1;
    icntl(id, 7)  = ordering == MumpsOrdering::amd ? 0 : 4;
    extract_pattern(matrix);
    id.n       = matrix.m();
    id.nnz_loc = static_cast<MUMPS_INT8>(rows.size());
    id.irn_loc = rows.data();
    id.jcn_loc = columns.data();
    if (ordering == MumpsOrdering::metis &&
        metis_pivot_order(rows, columns, id.n, comm.Comm(), pivot_order))
      {
        icntl(id, 7) = 1;
        if (comm.MyPID() == 0)
          id.perm_in = pivot_order.data();
      }
    if (!run_job(job_analyse, message))
      return false;

    const Epetra_Map &row_map = matrix.trilinos_matrix().RowMap();
    const int n_root = row_map.Comm().MyPID() == 0 ? id.n : 0;
    root_map    = std::make_unique<Epetra_Map>(id.n, n_root,
                                            row_map.IndexBase(),
                                            row_map.Comm());
    to_root     = std::make_unique<Epetra_Import>(*root_map, row_map);
    root_vector = std::make_unique<Epetra_Vector>(*root_map);
    analysed.remember(matrix);
    return true;
  }

  MumpsFactorizationReport
  MumpsSolver::factorize(const MatrixType &matrix)
  {
    MumpsFactorizationReport report;
    DMUMPS_STRUC_C          &id = mumps->id;
    // A new matrix object or a new sparsity: a fresh instance.
    if (!analysed.same(matrix) && !analyse(matrix, report.message))
      return report;
    report.ordering = ordering_name(infog(id, 7));

    extract_values(matrix);
    id.a_loc = values.data();
    // Too little working memory is MUMPS' estimate going wrong under
    // delayed pivots: give it more and factorize again.
    for (int attempt = 0;; ++attempt)
      {
        if (run_job(job_factorize, report.message))
          break;
        const int code = infog(id, 1);
        if ((code != -8 && code != -9) || attempt == 3)
          return report;
        icntl(id, 14) = std::max(icntl(id, 14), 20) * 2;
      }
    report.negative_pivots = infog(id, 12);
    if (const int null_pivots = infog(id, 28); null_pivots > 0)
      {
        report.message = "numerically singular matrix (" +
                         std::to_string(null_pivots) + " null pivots)";
        return report;
      }
    report.success = true;
    return report;
  }

  bool
  MumpsSolver::solve(VectorType &x, const VectorType &b, std::string &message)
  {
    DMUMPS_STRUC_C &id = mumps->id;
    root_vector->Import(b.trilinos_vector(), *to_root, Insert);
    id.nrhs = 1;
    id.lrhs = id.n;
    id.rhs  = root_vector->Values();
    if (!run_job(job_solve, message))
      return false;
    x.trilinos_vector().Export(*root_vector, *to_root, Insert);
    return true;
  }
} // namespace vbe
