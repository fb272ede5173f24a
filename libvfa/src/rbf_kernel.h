#pragma once

// The vectorised inner loops of RbfNetwork (private to libvfa). They are written as plain loops
// over fixed-size blocks of neurons with no cross-iteration dependence, which GCC and Clang turn
// into full-width SIMD code at -O2/-O3 for whatever ISA the build targets (SSE2, AVX2 + FMA or
// AVX-512); no intrinsics, so the portable build (-DVFA_NATIVE=OFF) is the same code.

#include <cmath>
#include <cstdint>
#include <cstring>

// The exp must be inlined into the neuron loops for them to vectorise; GCC's inliner gives up
// on some instantiations by itself.
#if defined(__GNUC__)
#define VFA_ALWAYS_INLINE inline __attribute__((always_inline))
#else
#define VFA_ALWAYS_INLINE inline
#endif

// Explicit fused multiply-adds where the hardware has them, and no implicit contraction anywhere
// (this file's users are compiled with -ffp-contract=off): the scalar remainder iterations and
// the SIMD body of a vectorised loop then perform identical IEEE operations, so V does not
// depend on how the loop was peeled, i.e. on the heap addresses of the neuron arrays.
#if defined(__FMA__)
#define VFA_FMA(a, b, c) std::fma((a), (b), (c))
#else
#define VFA_FMA(a, b, c) ((a) * (b) + (c))
#endif

namespace vfa::internal {

// Neuron counts are padded to this many (the widest SIMD width, 8 doubles on AVX-512); padding
// neurons have w = 0 and zero precision, so they add exactly 0 to every sum.
constexpr int kRbfPacket = 8;
// Neurons per block: the per-block scratch fits in L1 and on the stack.
constexpr int kRbfBlock = 256;

VFA_ALWAYS_INLINE double BitsToDouble(std::uint64_t bits) {
  double value;
  std::memcpy(&value, &bits, sizeof(value));
  return value;
}
VFA_ALWAYS_INLINE std::uint64_t DoubleToBits(double value) {
  std::uint64_t bits;
  std::memcpy(&bits, &value, sizeof(bits));
  return bits;
}

/// exp(-q) for q >= 0 with a relative error of about 2 ulp (Cody-Waite reduction by ln 2 and a
/// degree-13 Taylor polynomial on |r| <= ln(2)/2, whose truncation error is below 1e-17).
/// Arguments beyond 708 are clamped (exp(-708) = 3e-308, negligible next to any weight), which
/// keeps 2^n a normal number and the code branch-free.
VFA_ALWAYS_INLINE double ExpNegative(double q) {
  constexpr double kLog2e = 1.4426950408889634;
  constexpr double kLn2Hi = 6.93147180369123816490e-01;  // high bits of ln 2 (fdlibm)
  constexpr double kLn2Lo = 1.90821492927058770002e-10;  // ln 2 - kLn2Hi
  constexpr double kShifter = 0x1.8p52;  // adding it rounds to an integer kept in the low bits
  double x = -q;
  x = x < -708.0 ? -708.0 : x;
  const double shifted = VFA_FMA(x, kLog2e, kShifter);
  const double n = shifted - kShifter;
  const double r = VFA_FMA(-n, kLn2Lo, VFA_FMA(-n, kLn2Hi, x));
  // Horner form of sum_{k=0}^{13} r^k / k!.
  double p = 1.0 / 6227020800.0;
  p = VFA_FMA(p, r, 1.0 / 479001600.0);
  p = VFA_FMA(p, r, 1.0 / 39916800.0);
  p = VFA_FMA(p, r, 1.0 / 3628800.0);
  p = VFA_FMA(p, r, 1.0 / 362880.0);
  p = VFA_FMA(p, r, 1.0 / 40320.0);
  p = VFA_FMA(p, r, 1.0 / 5040.0);
  p = VFA_FMA(p, r, 1.0 / 720.0);
  p = VFA_FMA(p, r, 1.0 / 120.0);
  p = VFA_FMA(p, r, 1.0 / 24.0);
  p = VFA_FMA(p, r, 1.0 / 6.0);
  p = VFA_FMA(p, r, 0.5);
  p = VFA_FMA(p, r, 1.0);
  p = VFA_FMA(p, r, 1.0);
  // The low bits of `shifted` hold n in two's complement; 2^n has exponent field n + 1023.
  const std::uint64_t n_bits = DoubleToBits(shifted) - DoubleToBits(kShifter);
  const double two_to_n = BitsToDouble((n_bits + 1023u) << 52);
  return p * two_to_n;
}

/// q_i for neurons [start, start + len) at feature point u:
/// isotropic: precision_i * sum_k (mu_ik - u_k)^2; diagonal: sum_k precision_ik (mu_ik - u_k)^2.
/// `centers` and `precision` are column-major (rows = neurons, `stride` = rows per column).
inline void Exponents(const double* centers, const double* precision, int dim, bool diagonal,
                      long stride, int start, int len, const double* u, double* q) {
  for (int i = 0; i < len; ++i) q[i] = 0.0;
  for (int k = 0; k < dim; ++k) {
    const double* c = centers + k * stride + start;
    const double uk = u[k];
    if (diagonal) {
      const double* p = precision + k * stride + start;
      for (int i = 0; i < len; ++i) {
        const double t = c[i] - uk;
        q[i] += t * t * p[i];
      }
    } else {
      for (int i = 0; i < len; ++i) {
        const double t = c[i] - uk;
        q[i] += t * t;
      }
    }
  }
  if (!diagonal) {
    const double* p = precision + start;
    for (int i = 0; i < len; ++i) q[i] *= p[i];
  }
}

/// g_i = exp(-q_i), in place.
inline void ExpNegativeInPlace(int len, double* q) {
  for (int i = 0; i < len; ++i) q[i] = ExpNegative(q[i]);
}

/// The per-dimension column pointers of neurons [start, ...) and the point's coordinates, for
/// the fixed-dimension kernels (the caller declares the arrays __restrict).
template <int D, bool kDiagonal>
VFA_ALWAYS_INLINE void FixedDimColumns(const double* centers, const double* precision, long stride,
                                       int start, const double* u,
                                       const double* __restrict* c,
                                       const double* __restrict* p, double* uk) {
  for (int k = 0; k < D; ++k) {
    c[k] = centers + k * stride + start;
    p[k] = precision + (kDiagonal ? k * stride : 0) + start;
    uk[k] = u[k];
  }
}

/// One fused pass for neurons [start, start + len): out_i = w_i exp(-q_i(u)), with the input
/// dimension D a compile-time constant so the loop over dimensions unrolls into registers and
/// the whole body vectorises over neurons (no q array written and re-read per dimension).
template <int D, bool kDiagonal>
inline void WeightedGaussiansFixedDim(const double* centers, const double* precision,
                                      const double* weights, long stride, int start, int len,
                                      const double* u, double* __restrict out) {
  const double* __restrict c[D];
  const double* __restrict p[D];
  double uk[D];
  FixedDimColumns<D, kDiagonal>(centers, precision, stride, start, u, c, p, uk);
  const double* __restrict w = weights + start;
  for (int i = 0; i < len; ++i) {
    double q = 0.0;
    for (int k = 0; k < D; ++k) {
      const double t = c[k][i] - uk[k];
      if constexpr (kDiagonal) {
        q = VFA_FMA(t * t, p[k][i], q);
      } else {
        q = VFA_FMA(t, t, q);
      }
    }
    if constexpr (!kDiagonal) q *= p[0][i];
    out[i] = w[i] * ExpNegative(q);
  }
}

/// out_i = w_i exp(-q_i(u)) for any dimension: the fixed-dimension kernel for D <= 8 (the paper's
/// states have 2 and 5 dimensions), the blocked generic one beyond.
inline void WeightedGaussians(const double* centers, const double* precision,
                              const double* weights, int dim, bool diagonal, long stride,
                              int start, int len, const double* u, double* out) {
#define VFA_RBF_CASE(D)                                                                      \
  case D:                                                                                    \
    if (diagonal) {                                                                          \
      WeightedGaussiansFixedDim<D, true>(centers, precision, weights, stride, start, len, u, \
                                         out);                                               \
    } else {                                                                                 \
      WeightedGaussiansFixedDim<D, false>(centers, precision, weights, stride, start, len, u, \
                                          out);                                              \
    }                                                                                        \
    return;
  switch (dim) {
    VFA_RBF_CASE(1)
    VFA_RBF_CASE(2)
    VFA_RBF_CASE(3)
    VFA_RBF_CASE(4)
    VFA_RBF_CASE(5)
    VFA_RBF_CASE(6)
    VFA_RBF_CASE(7)
    VFA_RBF_CASE(8)
    default:
      break;
  }
#undef VFA_RBF_CASE
  Exponents(centers, precision, dim, diagonal, stride, start, len, u, out);
  ExpNegativeInPlace(len, out);
  for (int i = 0; i < len; ++i) out[i] *= weights[start + i];
}

/// sum of kRbfPacket-lane partial sums of x (len a multiple of kRbfPacket).
inline void AccumulateLanes(const double* x, int len, double* lanes) {
  for (int i = 0; i < len; i += kRbfPacket) {
    for (int l = 0; l < kRbfPacket; ++l) lanes[l] += x[i + l];
  }
}

inline double SumLanes(const double* lanes) {
  double total = 0.0;
  for (int l = 0; l < kRbfPacket; ++l) total += lanes[l];
  return total;
}

/// A Gaussian factor exp(-q) with q above this (exp(-700) = 1e-304) counts as exactly 0 in
/// RbfNetwork::SquaredError. Such a factor changes no cost or gradient entry at double
/// precision, but ExpNegative clamps it to exp(-708) = 3e-308 and its products with residuals
/// and weights are subnormal numbers, which x86 cores handle in microcode assists at about 100x
/// the cost of a normal operation: one centre that Rprop pushed far from the data made every
/// epoch 2.4x slower (docs/fitter_comparison.md). 700 rather than a smaller bound: factors
/// above it keep their (tiny) gradients, whose signs Rprop follows (a flush below exp(-460)
/// changed the trajectory of a structure-adaptation test; at 700 it is bit-identical).
constexpr double kNegligibleExponent = 700.0;

/// Per-call scratch and accumulators of the SquaredError*FixedDim kernels, for `total` (padded) neurons.
/// Accumulator arrays are column-major, `total` rows: acc_mu has D columns
/// (sum_k r_k w_i g_ik (u_k - mu_i)), acc_sigma 1 (isotropic: sum r w g |u - mu|^2) or D
/// (diagonal: per dimension), acc_w 1 (sum r g).
struct SquaredErrorScratch {
  double* g;          // total: the Gaussian factors of the current point
  double* dist2;      // total: |u - mu_i|^2 (isotropic only)
  double* acc_mu;     // total x D
  double* acc_sigma;  // total x (1 or D)
  double* acc_w;      // total
  double* e;          // total: r w_i g_i of the current point
};

/// The fused cost-and-gradient kernel for one pattern, D a compile-time constant, in two
/// halves around the caller's sum of V(u) = sum_i w_i g_i - sum theta (RbfNetwork::SquaredError
/// sums with Eigen, as before this kernel existed, so that training trajectories did not change):
/// SquaredErrorFactorsFixedDim writes g_i = exp(-q_i) (and |u - mu_i|^2, isotropic);
/// SquaredErrorAccumulateFixedDim adds the residual-weighted terms to the accumulators.
/// Simple loops, one array per statement, and the same unfused operations in the same order as
/// the Eigen array code they replace (this file's users are compiled with -ffp-contract=off):
/// GCC vectorises them at full width, where one loop over neurons reading D columns through an
/// array of pointers was left scalar (3x slower).
template <int D, bool kDiagonal>
inline void SquaredErrorFactorsFixedDim(const double* centers, const double* precision,
                                        long stride, int total, const double* u,
                                        const SquaredErrorScratch& s) {
  double* __restrict g = s.g;
  double* __restrict dist2 = s.dist2;
  double* __restrict q = kDiagonal ? g : dist2;
  for (int i = 0; i < total; ++i) q[i] = 0.0;
  for (int k = 0; k < D; ++k) {
    const double* __restrict c = centers + k * stride;
    const double* __restrict p = precision + (kDiagonal ? k * stride : 0);
    const double uk = u[k];
    for (int i = 0; i < total; ++i) {
      const double t = c[i] - uk;
      if constexpr (kDiagonal) {
        q[i] += t * t * p[i];
      } else {
        q[i] += t * t;
      }
    }
  }
  if constexpr (!kDiagonal) {
    const double* __restrict p = precision;
    for (int i = 0; i < total; ++i) g[i] = dist2[i] * p[i];
  }
  for (int i = 0; i < total; ++i) g[i] = g[i] > kNegligibleExponent ? 0.0 : ExpNegative(g[i]);
}

template <int D, bool kDiagonal>
inline void SquaredErrorAccumulateFixedDim(const double* centers, const double* weights,
                                           long stride, int total, const double* u, double r,
                                           const SquaredErrorScratch& s) {
  const double* __restrict g = s.g;
  const double* __restrict dist2 = s.dist2;
  const double* __restrict w = weights;
  double* __restrict acc_w = s.acc_w;
  double* __restrict e = s.e;
  for (int i = 0; i < total; ++i) {
    acc_w[i] += r * g[i];
    e[i] = r * w[i] * g[i];
  }
  for (int k = 0; k < D; ++k) {
    const double* __restrict c = centers + k * stride;
    double* __restrict acc_mu = s.acc_mu + k * total;
    double* __restrict acc_sigma = s.acc_sigma + (kDiagonal ? k * total : 0);
    const double uk = u[k];
    for (int i = 0; i < total; ++i) {
      const double t = uk - c[i];
      acc_mu[i] += e[i] * t;
      if constexpr (kDiagonal) acc_sigma[i] += e[i] * (t * t);
    }
  }
  if constexpr (!kDiagonal) {
    double* __restrict acc_sigma = s.acc_sigma;
    for (int i = 0; i < total; ++i) acc_sigma[i] += e[i] * dist2[i];
  }
}

}  // namespace vfa::internal
