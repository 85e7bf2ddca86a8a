#pragma once
/// Small dense kernels of the QP solver (control/qp): dot products and axpys on raw double
/// arrays, two lanes wide. Every kernel takes its length at run time and reads or writes exactly
/// that many elements (no padding assumed), so callers may pass any length >= 0.
#include <cmath>
#include <cstdint>
#include <cstring>

namespace usv::qp::detail {

/// Two doubles as one SIMD value (GCC/Clang vector extension; SSE2 on x86-64, NEON on AArch64,
/// plain scalar code elsewhere).
typedef double Double2 __attribute__((vector_size(16)));
/// Two 64-bit lanes of bits.
typedef std::uint64_t Bits2 __attribute__((vector_size(16)));

/// Unaligned load of p[0], p[1].
inline Double2 load2(const double* p) {
  Double2 v;
  std::memcpy(&v, p, sizeof(v));
  return v;
}

/// Unaligned store of v to p[0], p[1].
inline void store2(double* p, Double2 v) { std::memcpy(p, &v, sizeof(v)); }

/// Sum a[i] b[i] for i < n: two-lane partial sums, no reassociation flags needed.
inline double dot(const double* __restrict a, const double* __restrict b, int n) {
  Double2 s0 = {0.0, 0.0};
  Double2 s1 = {0.0, 0.0};
  int i = 0;
  for (; i + 4 <= n; i += 4) {
    s0 += load2(a + i) * load2(b + i);
    s1 += load2(a + i + 2) * load2(b + i + 2);
  }
  if (i + 2 <= n) {
    s0 += load2(a + i) * load2(b + i);
    i += 2;
  }
  s0 += s1;
  double s = s0[0] + s0[1];
  if (i < n) s += a[i] * b[i];
  return s;
}

/// dot(a0, b, n) and dot(a1, b, n), bit for bit, with one load of b for both rows.
inline void dot2(const double* __restrict a0, const double* __restrict a1, const double* __restrict b, int n,
                 double& out0, double& out1) {
  Double2 s00 = {0.0, 0.0};
  Double2 s01 = {0.0, 0.0};
  Double2 s10 = {0.0, 0.0};
  Double2 s11 = {0.0, 0.0};
  int i = 0;
  for (; i + 4 <= n; i += 4) {
    const Double2 b0 = load2(b + i);
    const Double2 b1 = load2(b + i + 2);
    s00 += load2(a0 + i) * b0;
    s01 += load2(a0 + i + 2) * b1;
    s10 += load2(a1 + i) * b0;
    s11 += load2(a1 + i + 2) * b1;
  }
  if (i + 2 <= n) {
    const Double2 b0 = load2(b + i);
    s00 += load2(a0 + i) * b0;
    s10 += load2(a1 + i) * b0;
    i += 2;
  }
  s00 += s01;
  s10 += s11;
  double r0 = s00[0] + s00[1];
  double r1 = s10[0] + s10[1];
  if (i < n) {
    r0 += a0[i] * b[i];
    r1 += a1[i] * b[i];
  }
  out0 = r0;
  out1 = r1;
}

/// y[i] += alpha x[i] for i < n, two lanes at a time (GCC 12 at -O2 left the element loop
/// scalar: 5 instructions an element under callgrind). Each element rounds as the element loop.
inline void axpy(double* __restrict y, double alpha, const double* __restrict x, int n) {
  const Double2 va = {alpha, alpha};
  int i = 0;
  for (; i + 2 <= n; i += 2) store2(y + i, load2(y + i) + va * load2(x + i));
  if (i < n) y[i] += alpha * x[i];
}

/// y[i] *= alpha for i < n, two lanes at a time (each element rounds as y[i] * alpha).
inline void scale(double* y, double alpha, int n) {
  const Double2 va = {alpha, alpha};
  int i = 0;
  for (; i + 2 <= n; i += 2) store2(y + i, load2(y + i) * va);
  if (i < n) y[i] *= alpha;
}

/// y0[i] += a0 x[i] and y1[i] += a1 x[i] for i < n: one load of x for two columns.
inline void axpy2(double* __restrict y0, double a0, double* __restrict y1, double a1, const double* __restrict x,
                  int n) {
  const Double2 v0 = {a0, a0};
  const Double2 v1 = {a1, a1};
  int i = 0;
  for (; i + 2 <= n; i += 2) {
    const Double2 xi = load2(x + i);
    store2(y0 + i, load2(y0 + i) + v0 * xi);
    store2(y1 + i, load2(y1 + i) + v1 * xi);
  }
  if (i < n) {
    y0[i] += a0 * x[i];
    y1[i] += a1 * x[i];
  }
}

/// y0[i] += a0 xa[i] + b0 xb[i] and y1[i] += a1 xa[i] + b1 xb[i] for i < n: two columns
/// updated by two vectors with one load and one store of each column per element pair.
inline void axpy2x2(double* __restrict y0, double* __restrict y1, const double* __restrict xa, double a0, double a1,
                    const double* __restrict xb, double b0, double b1, int n) {
  const Double2 va0 = {a0, a0};
  const Double2 va1 = {a1, a1};
  const Double2 vb0 = {b0, b0};
  const Double2 vb1 = {b1, b1};
  int i = 0;
  for (; i + 2 <= n; i += 2) {
    const Double2 pa = load2(xa + i);
    const Double2 pb = load2(xb + i);
    store2(y0 + i, load2(y0 + i) + (va0 * pa + vb0 * pb));
    store2(y1 + i, load2(y1 + i) + (va1 * pa + vb1 * pb));
  }
  if (i < n) {
    y0[i] += a0 * xa[i] + b0 * xb[i];
    y1[i] += a1 * xa[i] + b1 * xb[i];
  }
}

/// Largest magnitude a QP's data may have: products of two such values (H x, A x, g'x) stay far
/// from overflow (1e300 < 1.8e308), so a finite problem keeps a finite objective and residuals.
inline constexpr double kMaxDataMagnitude = 1e150;

/// True when every p[i], i < n, is at most kMaxDataMagnitude in magnitude: finite and small
/// enough in one pass. On two lanes without masks (a bool accumulator, and masks of vector
/// comparisons, left GCC's loop scalar: 8 instructions an entry): the running maximum and minimum
/// (maxpd / minpd), and the sum of p[i] * 0, which is NaN once an entry is NaN or infinite (a
/// NaN can slip past a maximum). The QP validates H, g and a changed A with it.
inline bool all_within_magnitude(const double* p, int n) {
  const Double2 zero = {0.0, 0.0};
  Double2 hi = zero;
  Double2 lo = zero;
  Double2 poison = zero;
  int i = 0;
  for (; i + 2 <= n; i += 2) {
    const Double2 v = load2(p + i);
    hi = hi > v ? hi : v;
    lo = lo < v ? lo : v;
    poison += v * zero;
  }
  bool all = hi[0] <= kMaxDataMagnitude && hi[1] <= kMaxDataMagnitude && lo[0] >= -kMaxDataMagnitude &&
             lo[1] >= -kMaxDataMagnitude && poison[0] == 0.0 && poison[1] == 0.0;
  if (i < n) all = all && std::fabs(p[i]) <= kMaxDataMagnitude;
  return all;
}

/// Copies src[i] to dst[i], i < n, setting changed[i] (nonzero) where the bits differed and
/// leaving the other flags as they were: a bitwise comparison (-0.0 differs from 0.0, a NaN from
/// itself). Two lanes at a time (an element loop stayed scalar: 6 instructions an entry).
inline void copy_marking_differences(const double* __restrict src, double* __restrict dst,
                                     std::uint64_t* __restrict changed, int n) {
  int i = 0;
  for (; i + 2 <= n; i += 2) {
    Bits2 x;
    Bits2 y;
    Bits2 c;
    std::memcpy(&x, src + i, sizeof(x));
    std::memcpy(&y, dst + i, sizeof(y));
    std::memcpy(&c, changed + i, sizeof(c));
    c |= x ^ y;
    std::memcpy(changed + i, &c, sizeof(c));
    std::memcpy(dst + i, &x, sizeof(x));
  }
  if (i < n) {
    std::uint64_t x = 0;
    std::uint64_t y = 0;
    std::memcpy(&x, src + i, sizeof(x));
    std::memcpy(&y, dst + i, sizeof(y));
    changed[i] |= x ^ y;
    dst[i] = src[i];
  }
}

}  // namespace usv::qp::detail
