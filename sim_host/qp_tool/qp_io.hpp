#pragma once
/// QP files on the host: the documented text format (reader and writer) and the binary
/// QPSEQv1 reference format of shared/data/qp (reader). Sizes are run-time values here;
/// usv-qp maps records onto the fixed-size solver. See docs/qp.md for the text format.
#include <Eigen/Core>

#include <iosfwd>
#include <string>
#include <vector>

#include "qp/qp_types.hpp"

namespace usv::qp_io {

/// One QP with run-time sizes: n variables, m general rows (dense, column-major Eigen).
struct QpRecord {
  int n = 0;                 ///< variables
  int m = 0;                 ///< general rows
  Eigen::MatrixXd H;         ///< n x n, symmetric positive definite
  Eigen::VectorXd g;         ///< n
  Eigen::VectorXd lb;        ///< n, -inf allowed
  Eigen::VectorXd ub;        ///< n, +inf allowed
  Eigen::MatrixXd A;         ///< m x n
  Eigen::VectorXd lbA;       ///< m, -inf allowed
  Eigen::VectorXd ubA;       ///< m, +inf allowed
  bool has_reference = false;  ///< x_ref present
  Eigen::VectorXd x_ref;     ///< n, reference solution (optional)
  double objective_ref = 0.0;  ///< reference objective (qpseq only; NaN when absent)

  /// Resizes every member for (n, m): H = I, g = 0, free bounds, A = 0, free rows.
  void resize(int n_vars, int m_rows);
};

/// Header fields of a QPSEQv1 file (see shared/data/qp/README.md).
struct QpSeqHeader {
  int n = 0;       ///< variables
  int m = 0;       ///< all two-sided constraints (the first ms are bounds on x[0..ms-1])
  int ms = 0;      ///< simple bounds
  int count = 0;   ///< records T
};

/// Parses every record of the text format from `in`. On failure returns false and sets
/// `error` to one line naming the problem ("line 7: expected 'g', found 'x'").
bool read_qp_text(std::istream& in, std::vector<QpRecord>& out, std::string& error);

/// Writes one record in the text format (17 significant digits, so reading it back is exact).
void write_qp_text(std::ostream& out, const QpRecord& qp);

/// Writes the text-format file comment header (format name and version).
void write_qp_text_header(std::ostream& out);

/// Reads a QPSEQv1 file. On failure returns false and sets `error` to one line.
bool read_qpseq(const std::string& path, QpSeqHeader& header, std::vector<QpRecord>& out, std::string& error);

/// Copies a fixed-size problem into a record (for dumping solver inputs from host code).
template <int N, int M>
QpRecord to_record(const usv::qp::QpProblem<N, M>& qp) {
  QpRecord r;
  r.resize(N, M);
  r.H = qp.H;
  r.g = qp.g;
  r.lb = qp.lb;
  r.ub = qp.ub;
  if constexpr (M > 0) {
    r.A = qp.A;
    r.lbA = qp.lbA;
    r.ubA = qp.ubA;
  }
  return r;
}

/// Copies a record into a fixed-size problem, padding: variables n..N-1 get H = 1, g = 0 and
/// free bounds (so they stay 0), rows m..M-1 are zero with free bounds. Requires n <= N, m <= M.
template <int N, int M>
void to_problem(const QpRecord& r, usv::qp::QpProblem<N, M>& qp) {
  qp = usv::qp::QpProblem<N, M>{};
  qp.H.topLeftCorner(r.n, r.n) = r.H;
  qp.g.head(r.n) = r.g;
  qp.lb.head(r.n) = r.lb;
  qp.ub.head(r.n) = r.ub;
  if constexpr (M > 0) {
    qp.A.topLeftCorner(r.m, r.n) = r.A;
    qp.lbA.head(r.m) = r.lbA;
    qp.ubA.head(r.m) = r.ubA;
  }
}

}  // namespace usv::qp_io
