#include "qp_io.hpp"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <istream>
#include <limits>
#include <ostream>
#include <sstream>
#include <utility>

namespace usv::qp_io {

void QpRecord::resize(int n_vars, int m_rows) {
  const double inf = std::numeric_limits<double>::infinity();
  n = n_vars;
  m = m_rows;
  H = Eigen::MatrixXd::Identity(n, n);
  g = Eigen::VectorXd::Zero(n);
  lb = Eigen::VectorXd::Constant(n, -inf);
  ub = Eigen::VectorXd::Constant(n, inf);
  A = Eigen::MatrixXd::Zero(m, n);
  lbA = Eigen::VectorXd::Constant(m, -inf);
  ubA = Eigen::VectorXd::Constant(m, inf);
  has_reference = false;
  x_ref = Eigen::VectorXd::Zero(n);
  objective_ref = std::numeric_limits<double>::quiet_NaN();
}

namespace {

// Whitespace tokenizer over the whole text, '#' to end of line is a comment.
class Tokens {
 public:
  explicit Tokens(std::string text) : text_(std::move(text)) {}

  // Next token; false at end of input.
  bool next(std::string& tok) {
    skip();
    if (pos_ >= text_.size()) return false;
    token_line_ = line_;
    const std::size_t start = pos_;
    while (pos_ < text_.size() && !std::isspace(static_cast<unsigned char>(text_[pos_])) && text_[pos_] != '#') ++pos_;
    tok.assign(text_, start, pos_ - start);
    return true;
  }
  int line() const { return token_line_; }
  // Characters not yet read: an upper bound on the numbers still to come.
  std::size_t remaining() const { return text_.size() - pos_; }

 private:
  void skip() {
    while (pos_ < text_.size()) {
      const char c = text_[pos_];
      if (c == '\n') {
        ++line_;
        ++pos_;
      } else if (std::isspace(static_cast<unsigned char>(c))) {
        ++pos_;
      } else if (c == '#') {
        while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
      } else {
        break;
      }
    }
  }
  std::string text_;
  std::size_t pos_ = 0;
  int line_ = 1;
  int token_line_ = 1;
};

bool parse_number(const std::string& tok, double& value) {
  if (tok.empty()) return false;
  errno = 0;
  char* end = nullptr;
  value = std::strtod(tok.c_str(), &end);
  return end == tok.c_str() + tok.size();
}

bool parse_int(const std::string& tok, int& value) {
  if (tok.empty()) return false;
  char* end = nullptr;
  const long v = std::strtol(tok.c_str(), &end, 10);
  if (end != tok.c_str() + tok.size() || v < 0 || v > 100000) return false;
  value = static_cast<int>(v);
  return true;
}

std::string where(const Tokens& t) { return "line " + std::to_string(t.line()) + ": "; }

bool expect_word(Tokens& t, const char* word, std::string& error) {
  std::string tok;
  if (!t.next(tok)) {
    error = "unexpected end of file, expected '" + std::string(word) + "'";
    return false;
  }
  if (tok != word) {
    error = where(t) + "expected '" + word + "', found '" + tok + "'";
    return false;
  }
  return true;
}

bool read_numbers(Tokens& t, const char* what, double* dst, long count, std::string& error) {
  std::string tok;
  for (long i = 0; i < count; ++i) {
    if (!t.next(tok)) {
      error = std::string("unexpected end of file in '") + what + "' (" + std::to_string(i) + " of " +
              std::to_string(count) + " numbers)";
      return false;
    }
    if (!parse_number(tok, dst[i])) {
      error = where(t) + "'" + tok + "' is not a number (in '" + what + "', entry " + std::to_string(i) + ")";
      return false;
    }
  }
  return true;
}

// Row-major numbers into a column-major matrix.
bool read_matrix(Tokens& t, const char* what, Eigen::MatrixXd& mat, std::string& error) {
  std::vector<double> buf(static_cast<std::size_t>(mat.rows() * mat.cols()));
  if (!read_numbers(t, what, buf.data(), static_cast<long>(buf.size()), error)) return false;
  for (Eigen::Index r = 0; r < mat.rows(); ++r)
    for (Eigen::Index c = 0; c < mat.cols(); ++c) mat(r, c) = buf[static_cast<std::size_t>(r * mat.cols() + c)];
  return true;
}

bool read_section(Tokens& t, const char* word, Eigen::VectorXd& v, std::string& error) {
  return expect_word(t, word, error) && read_numbers(t, word, v.data(), static_cast<long>(v.size()), error);
}

void put(std::ostream& out, double v) {
  if (std::isinf(v)) {
    out << (v > 0 ? "inf" : "-inf");
  } else if (std::isnan(v)) {
    out << "nan";
  } else {
    char buf[40];
    std::snprintf(buf, sizeof(buf), "%.17g", v);
    out << buf;
  }
}

void put_vector(std::ostream& out, const char* word, const Eigen::VectorXd& v) {
  out << word;
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    out << ' ';
    put(out, v(i));
  }
  out << '\n';
}

void put_matrix(std::ostream& out, const char* word, const Eigen::MatrixXd& mat) {
  out << word << '\n';
  for (Eigen::Index r = 0; r < mat.rows(); ++r) {
    for (Eigen::Index c = 0; c < mat.cols(); ++c) {
      if (c > 0) out << ' ';
      put(out, mat(r, c));
    }
    out << '\n';
  }
}

}  // namespace

bool read_qp_text(std::istream& in, std::vector<QpRecord>& out, std::string& error) {
  std::ostringstream all;
  all << in.rdbuf();
  Tokens t(all.str());
  std::string tok;
  out.clear();
  while (t.next(tok)) {
    if (tok != "qp") {
      error = where(t) + "expected 'qp' (start of a record), found '" + tok + "'";
      return false;
    }
    QpRecord r;
    int n = 0;
    int m = 0;
    if (!t.next(tok) || !parse_int(tok, n) || n < 1) {
      error = where(t) + "expected the variable count n >= 1 after 'qp'";
      return false;
    }
    if (!t.next(tok) || !parse_int(tok, m)) {
      error = where(t) + "expected the row count m >= 0 after 'qp " + std::to_string(n) + "'";
      return false;
    }
    // Every number takes at least one character: refuse sizes the rest of the text cannot hold
    // before allocating them ("qp 100000 100000" would ask for 80 GB).
    const auto nn = static_cast<std::uint64_t>(n);
    const auto mm = static_cast<std::uint64_t>(m);
    const std::uint64_t numbers = nn * nn + 3U * nn + mm * nn + 2U * mm;
    if (numbers > t.remaining()) {
      error = where(t) + "unexpected end of file: 'qp " + std::to_string(n) + " " + std::to_string(m) + "' needs " +
              std::to_string(numbers) + " numbers, more than the rest of the file can hold";
      return false;
    }
    r.resize(n, m);
    if (!expect_word(t, "H", error) || !read_matrix(t, "H", r.H, error)) return false;
    if (!read_section(t, "g", r.g, error) || !read_section(t, "lb", r.lb, error) ||
        !read_section(t, "ub", r.ub, error)) {
      return false;
    }
    if (!expect_word(t, "A", error) || !read_matrix(t, "A", r.A, error)) return false;
    if (!read_section(t, "lbA", r.lbA, error) || !read_section(t, "ubA", r.ubA, error)) return false;
    if (!t.next(tok)) {
      error = "unexpected end of file, expected 'x_ref' or 'end'";
      return false;
    }
    if (tok == "x_ref") {
      if (!read_numbers(t, "x_ref", r.x_ref.data(), n, error)) return false;
      r.has_reference = true;
      if (!t.next(tok)) {
        error = "unexpected end of file, expected 'end'";
        return false;
      }
    }
    if (tok != "end") {
      error = where(t) + "expected 'end', found '" + tok + "'";
      return false;
    }
    out.push_back(std::move(r));
  }
  if (out.empty()) {
    error = "no QP record found (a record starts with 'qp <n> <m>')";
    return false;
  }
  return true;
}

void write_qp_text_header(std::ostream& out) {
  out << "# usv-qp text format v1: min 1/2 x'Hx + g'x  s.t.  lb <= x <= ub,  lbA <= A x <= ubA\n";
}

void write_qp_text(std::ostream& out, const QpRecord& qp) {
  out << "qp " << qp.n << ' ' << qp.m << '\n';
  put_matrix(out, "H", qp.H);
  put_vector(out, "g", qp.g);
  put_vector(out, "lb", qp.lb);
  put_vector(out, "ub", qp.ub);
  put_matrix(out, "A", qp.A);
  put_vector(out, "lbA", qp.lbA);
  put_vector(out, "ubA", qp.ubA);
  if (qp.has_reference) put_vector(out, "x_ref", qp.x_ref);
  out << "end\n";
}

bool read_qpseq(const std::string& path, QpSeqHeader& header, std::vector<QpRecord>& out, std::string& error) {
  static_assert(sizeof(double) == 8 && sizeof(std::int32_t) == 4, "QPSEQv1 needs 8-byte doubles");
  const std::uint16_t probe = 1;
  if (*reinterpret_cast<const unsigned char*>(&probe) != 1) {
    error = "qpseq: this reader supports little-endian hosts only";
    return false;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    error = "cannot open '" + path + "'";
    return false;
  }
  char head[80];
  if (!in.read(head, sizeof(head))) {
    error = "'" + path + "' is shorter than the 80-byte QPSEQv1 header";
    return false;
  }
  if (std::memcmp(head, "QPSEQv1\0", 8) != 0) {
    error = "'" + path + "' is not a QPSEQv1 file (bad magic)";
    return false;
  }
  std::int32_t ints[8];
  std::memcpy(ints, head + 8, sizeof(ints));
  header.n = ints[0];
  header.m = ints[1];
  header.ms = ints[2];
  header.count = ints[3];
  const int n = header.n;
  const int m = header.m;
  const int ms = header.ms;
  if (n < 1 || n > 10000 || m < 0 || ms < 0 || ms > m || ms > n || header.count < 0) {
    error = "qpseq header has inconsistent sizes n=" + std::to_string(n) + " m=" + std::to_string(m) +
            " ms=" + std::to_string(ms) + " T=" + std::to_string(header.count);
    return false;
  }
  const int rows = m - ms;
  const std::size_t per = static_cast<std::size_t>(n) * static_cast<std::size_t>(n) + static_cast<std::size_t>(n) +
                          static_cast<std::size_t>(rows) * static_cast<std::size_t>(n) +
                          2U * static_cast<std::size_t>(m) + static_cast<std::size_t>(n) + 3U;
  // Check the records against the file size before allocating them: a 100-byte file can declare
  // sizes worth gigabytes. (A stream that cannot seek, a pipe, is read on as before.)
  std::streamoff file_size = -1;
  const std::streampos body_start = in.tellg();
  if (body_start != std::streampos(-1) && in.seekg(0, std::ios::end)) {
    file_size = static_cast<std::streamoff>(in.tellg());
    in.seekg(body_start);
  }
  in.clear();
  if (file_size >= static_cast<std::streamoff>(sizeof(head)) && header.count > 0) {
    const std::uint64_t body = static_cast<std::uint64_t>(file_size) - sizeof(head);
    const std::uint64_t whole = body / (per * sizeof(double));
    if (whole < static_cast<std::uint64_t>(header.count)) {
      error = "'" + path + "' is truncated: record " + std::to_string(whole) + " of " + std::to_string(header.count) +
              " incomplete";
      return false;
    }
  }
  std::vector<double> buf(header.count > 0 ? per : 0);  // no record, no buffer
  out.clear();
  out.reserve(static_cast<std::size_t>(header.count));
  for (int t = 0; t < header.count; ++t) {
    if (!in.read(reinterpret_cast<char*>(buf.data()), static_cast<std::streamsize>(per * sizeof(double)))) {
      error = "'" + path + "' is truncated: record " + std::to_string(t) + " of " + std::to_string(header.count) +
              " incomplete";
      return false;
    }
    QpRecord r;
    r.resize(n, rows);
    const double* p = buf.data();
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) r.H(i, j) = *p++;
    for (int i = 0; i < n; ++i) r.g(i) = *p++;
    for (int i = 0; i < rows; ++i)
      for (int j = 0; j < n; ++j) r.A(i, j) = *p++;
    const double* bu = p;
    const double* bl = p + m;
    for (int i = 0; i < ms; ++i) {
      r.ub(i) = bu[i];
      r.lb(i) = bl[i];
    }
    for (int i = 0; i < rows; ++i) {
      r.ubA(i) = bu[ms + i];
      r.lbA(i) = bl[ms + i];
    }
    p += 2 * m;
    for (int i = 0; i < n; ++i) r.x_ref(i) = *p++;
    r.has_reference = true;
    r.objective_ref = *p++;
    out.push_back(std::move(r));
  }
  char extra = 0;
  if (in.read(&extra, 1)) {
    error = "'" + path + "' has trailing bytes after " + std::to_string(header.count) + " records";
    return false;
  }
  return true;
}

}  // namespace usv::qp_io
