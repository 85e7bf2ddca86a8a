// Fuzz target: the QP file readers of usv-qp (sim_host/qp_tool/qp_io.*, docs/qp.md): the text
// format (read_qp_text) and the binary QPSEQv1 format (read_qpseq, read from a memfd).
//
// Input: the file, any bytes; both readers read it. Checked: each returns; a failure gives one
// non-empty line; a success gives records whose matrices and vectors have the sizes the record
// (or the qpseq header) declares. A text success is written back with write_qp_text and read
// again: the documented bit-exact round trip (NaN compares as NaN). Records up to 8 variables and
// 6 rows are also copied into a fixed-size problem (to_problem) and solved.
#include <sys/mman.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "fuzz_support.hpp"
#include "qp/qp_solver.hpp"
#include "qp_io.hpp"

namespace {

using usv::qp_io::QpRecord;

void check_error(const std::string& error) {
  FUZZ_CHECK(!error.empty(), "a failure sets an error");
  FUZZ_CHECK(error.find('\n') == std::string::npos, "the error is one line");
}

void check_sizes(const QpRecord& r) {
  FUZZ_CHECK(r.n >= 1 && r.m >= 0, "n >= 1, m >= 0");
  FUZZ_CHECK(r.H.rows() == r.n && r.H.cols() == r.n, "H is n x n");
  FUZZ_CHECK(r.g.size() == r.n && r.lb.size() == r.n && r.ub.size() == r.n && r.x_ref.size() == r.n, "n-vectors");
  FUZZ_CHECK(r.A.rows() == r.m && r.A.cols() == r.n, "A is m x n");
  FUZZ_CHECK(r.lbA.size() == r.m && r.ubA.size() == r.m, "m-vectors");
}

// Bitwise equal, or both NaN (the text format writes every NaN as "nan").
bool same(double a, double b) { return (std::isnan(a) && std::isnan(b)) || std::memcmp(&a, &b, sizeof a) == 0; }
template <typename Derived>
bool same(const Eigen::DenseBase<Derived>& a, const Eigen::DenseBase<Derived>& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) return false;
  for (Eigen::Index i = 0; i < a.rows(); ++i)
    for (Eigen::Index j = 0; j < a.cols(); ++j)
      if (!same(a(i, j), b(i, j))) return false;
  return true;
}
bool same(const QpRecord& a, const QpRecord& b) {
  return a.n == b.n && a.m == b.m && same(a.H, b.H) && same(a.g, b.g) && same(a.lb, b.lb) && same(a.ub, b.ub) &&
         same(a.A, b.A) && same(a.lbA, b.lbA) && same(a.ubA, b.ubA) && a.has_reference == b.has_reference &&
         (!a.has_reference || same(a.x_ref, b.x_ref));
}

void solve_small(const QpRecord& r) {
  if (r.n > 8 || r.m > 6) return;
  static usv::qp::QpProblem<8, 6> qp;
  static usv::qp::QpSolver<8, 6> solver;
  usv::qp_io::to_problem(r, qp);
  const usv::qp::QpStatus s = solver.solve(qp);
  FUZZ_CHECK(static_cast<unsigned>(s) <= static_cast<unsigned>(usv::qp::QpStatus::kInvalid), "a documented status");
}

void text_reader(const std::string& bytes) {
  std::istringstream in(bytes);
  std::vector<QpRecord> records;
  std::string error;
  if (!usv::qp_io::read_qp_text(in, records, error)) {
    check_error(error);
    return;
  }
  FUZZ_CHECK(!records.empty(), "a successful read has a record");
  std::ostringstream out;
  usv::qp_io::write_qp_text_header(out);
  for (const QpRecord& r : records) {
    check_sizes(r);
    usv::qp_io::write_qp_text(out, r);
  }
  std::istringstream again_in(out.str());
  std::vector<QpRecord> again;
  FUZZ_CHECK(usv::qp_io::read_qp_text(again_in, again, error), "written records read back");
  FUZZ_CHECK(again.size() == records.size(), "same number of records after the round trip");
  for (std::size_t i = 0; i < records.size(); ++i) FUZZ_CHECK(same(records[i], again[i]), "bit-exact round trip");
  for (const QpRecord& r : records) solve_small(r);
}

void qpseq_reader(const std::uint8_t* data, std::size_t size) {
  static const int fd = memfd_create("fuzz_qpseq", 0);
  FUZZ_CHECK(fd >= 0, "memfd_create");
  FUZZ_CHECK(ftruncate(fd, 0) == 0, "ftruncate");
  std::size_t done = 0;
  while (done < size) {
    const ssize_t n = pwrite(fd, data + done, size - done, static_cast<off_t>(done));
    FUZZ_CHECK(n > 0, "pwrite");
    done += static_cast<std::size_t>(n);
  }
  const std::string path = "/proc/self/fd/" + std::to_string(fd);
  usv::qp_io::QpSeqHeader header;
  std::vector<QpRecord> records;
  std::string error;
  if (!usv::qp_io::read_qpseq(path, header, records, error)) {
    check_error(error);
    return;
  }
  FUZZ_CHECK(header.n >= 1 && header.m >= 0 && header.ms >= 0 && header.ms <= header.m && header.ms <= header.n,
             "consistent qpseq header");
  FUZZ_CHECK(records.size() == static_cast<std::size_t>(header.count), "count records");
  for (const QpRecord& r : records) {
    check_sizes(r);
    FUZZ_CHECK(r.n == header.n && r.m == header.m - header.ms && r.has_reference, "records of the header's size");
    solve_small(r);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  text_reader(std::string(reinterpret_cast<const char*>(data), size));
  qpseq_reader(data, size);
  return 0;
}
