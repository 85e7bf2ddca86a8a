#pragma once
/// Small dense kernels of the QP solver (control/qp): dot products and axpys on raw double
/// arrays, two lanes wide. Every kernel takes its length at run time and reads or writes exactly
/// that many elements (no padding assumed), so callers may pass any length >= 0.
#include <cstring>

namespace usv::qp::detail {

/// Two doubles as one SIMD value (GCC/Clang vector extension; SSE2 on x86-64, NEON on AArch64,
/// plain scalar code elsewhere).
typedef double Double2 __attribute__((vector_size(16)));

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

/// y[i] += alpha x[i] for i < n (the even-length main loop vectorizes at -O2).
inline void axpy(double* __restrict y, double alpha, const double* __restrict x, int n) {
  const int even = n & ~1;
  for (int i = 0; i < even; ++i) y[i] += alpha * x[i];
  if (even != n) y[even] += alpha * x[even];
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

/// True when every p[i], i < n, is finite: 0 x is (+-)0 for finite x and NaN otherwise.
inline bool all_finite(const double* p, int n) {
  Double2 s0 = {0.0, 0.0};
  Double2 s1 = {0.0, 0.0};
  int i = 0;
  for (; i + 4 <= n; i += 4) {
    s0 += load2(p + i) * 0.0;
    s1 += load2(p + i + 2) * 0.0;
  }
  s0 += s1;
  double s = s0[0] + s0[1];
  for (; i < n; ++i) s += p[i] * 0.0;
  return s == 0.0;
}

}  // namespace usv::qp::detail
