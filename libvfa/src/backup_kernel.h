#pragma once

// The inner loop of PatternValueIteration's backups (private to libvfa): at one successor u, the
// sums over the neurons near u that a backup needs, in one pass over a window of the pattern's
// candidate neurons, with the Gaussian factors kept in an L1-sized block. It replaced two Eigen
// matrix products over (candidates x actions) per pattern, followed by an exp and a clip loop over
// that matrix of several MB, which summed every candidate at every successor
// (docs/benchmarks.md, "Value iteration").
//
// Same rules as rbf_kernel.h: plain loops that GCC vectorises, explicit FMAs, and its users are
// compiled with -ffp-contract=off, so the sums do not depend on how a loop was peeled; partial
// sums are kept in kRbfPacket lanes added in a fixed order, so they do not depend on the thread
// count either.

#include <algorithm>

#include "rbf_kernel.h"

namespace vfa::internal {

/// The sums of one backup at feature point u over the neurons [start, start + len) (`start` and
/// `len` multiples of kRbfPacket; padding neurons have weight, unit and value 0) that lie within
/// the cutoff box of u: every |mu_ik - u_k| <= cutoff sigma_ik, i.e. (mu_ik - u_k)^2 p_ik <=
/// half_cutoff2 = cutoff^2 / 2, with p = 1 / (2 sigma^2) in `precision` (one row if isotropic, D
/// if diagonal; column-major with `stride` rows, like `centers`). With g_i = exp(-q_i(u)) as in
/// rbf_kernel.h, over those neurons:
///   *weighted = sum_i weight_i g_i,  *mass = sum_i unit_i g_i,  *inside = sum_i unit_i,
///   *top = max(0, max over i with g_i >= clip_gaussian of value_i).
/// kD > 0 fixes the dimension at compile time (the loop over dimensions unrolls); kD = 0 reads
/// it from `dim`.
template <int kD, bool kDiagonal>
inline void BackupSums(const double* centers, const double* precision, const double* weight,
                       const double* unit, const double* value, long stride, int start, int len,
                       int dim, const double* u, double half_cutoff2, double clip_gaussian,
                       double* weighted, double* mass, double* inside, double* top) {
  const int d = kD > 0 ? kD : dim;
  double q[kRbfBlock], far[kRbfBlock];  // the Gaussians; 1 inside the cutoff box, else 0
  double lane_weighted[kRbfPacket] = {}, lane_mass[kRbfPacket] = {};
  double lane_inside[kRbfPacket] = {}, lane_top[kRbfPacket] = {};
  for (int block = start; block < start + len; block += kRbfBlock) {
    const int size = std::min(kRbfBlock, start + len - block);
    if constexpr (kD > 0) {
      // One pass with the dimensions unrolled into registers (as WeightedGaussiansFixedDim).
      const double* __restrict c[kD];
      const double* __restrict p[kD];
      double uk[kD];
      FixedDimColumns<kD, kDiagonal>(centers, precision, stride, block, u, c, p, uk);
      for (int i = 0; i < size; ++i) {
        double qi = 0.0, fi = 0.0;
        for (int k = 0; k < kD; ++k) {
          const double t = c[k][i] - uk[k];
          const double z = kDiagonal ? t * t * p[k][i] : t * t;
          qi += z;
          fi = fi < z ? z : fi;
        }
        if constexpr (!kDiagonal) {
          qi *= p[0][i];
          fi *= p[0][i];
        }
        // A 0/1 factor rather than a select or a conditional exp, which GCC does not vectorise.
        const double keep = fi <= half_cutoff2 ? 1.0 : 0.0;
        q[i] = keep * ExpNegative(qi);
        far[i] = keep;
      }
    } else {
      for (int i = 0; i < size; ++i) q[i] = far[i] = 0.0;
      // q_i and, in far_i, the largest per-dimension term (t^2 p, or t^2 if isotropic).
      for (int k = 0; k < d; ++k) {
        const double* __restrict c = centers + k * stride + block;
        const double* __restrict p = precision + (kDiagonal ? k * stride : 0) + block;
        const double uk = u[k];
        for (int i = 0; i < size; ++i) {
          const double t = c[i] - uk;
          const double z = kDiagonal ? t * t * p[i] : t * t;
          q[i] += z;
          far[i] = far[i] < z ? z : far[i];
        }
      }
      if constexpr (!kDiagonal) {
        const double* __restrict p = precision + block;
        for (int i = 0; i < size; ++i) {
          q[i] *= p[i];
          far[i] *= p[i];
        }
      }
      for (int i = 0; i < size; ++i) {
        const double keep = far[i] <= half_cutoff2 ? 1.0 : 0.0;
        q[i] = keep * ExpNegative(q[i]);
        far[i] = keep;
      }
    }
    const double* __restrict w = weight + block;
    const double* __restrict m = unit + block;
    const double* __restrict v = value + block;
    for (int i = 0; i < size; i += kRbfPacket) {
      for (int l = 0; l < kRbfPacket; ++l) {
        const double g = q[i + l];
        lane_weighted[l] = VFA_FMA(w[i + l], g, lane_weighted[l]);
        lane_mass[l] = VFA_FMA(m[i + l], g, lane_mass[l]);
        lane_inside[l] = VFA_FMA(m[i + l], far[i + l], lane_inside[l]);
        const double candidate = g >= clip_gaussian ? v[i + l] : 0.0;
        lane_top[l] = lane_top[l] < candidate ? candidate : lane_top[l];
      }
    }
  }
  *weighted = SumLanes(lane_weighted);
  *mass = SumLanes(lane_mass);
  *inside = SumLanes(lane_inside);
  double best = 0.0;
  for (int l = 0; l < kRbfPacket; ++l) best = best < lane_top[l] ? lane_top[l] : best;
  *top = best;
}

/// BackupSums with the dimension dispatched to a fixed-size instantiation for D <= 8.
inline void BackupSumsAnyDim(const double* centers, const double* precision, const double* weight,
                             const double* unit, const double* value, long stride, int start,
                             int len, int dim, bool diagonal, const double* u, double half_cutoff2,
                             double clip_gaussian, double* weighted, double* mass, double* inside,
                             double* top) {
  auto kernel = diagonal ? BackupSums<0, true> : BackupSums<0, false>;
  switch (dim) {
#define VFA_BACKUP_CASE(D)                                          \
  case D:                                                           \
    kernel = diagonal ? BackupSums<D, true> : BackupSums<D, false>; \
    break;
    VFA_BACKUP_CASE(1)
    VFA_BACKUP_CASE(2)
    VFA_BACKUP_CASE(3)
    VFA_BACKUP_CASE(4)
    VFA_BACKUP_CASE(5)
    VFA_BACKUP_CASE(6)
    VFA_BACKUP_CASE(7)
    VFA_BACKUP_CASE(8)
#undef VFA_BACKUP_CASE
    default:
      break;
  }
  kernel(centers, precision, weight, unit, value, stride, start, len, dim, u, half_cutoff2,
         clip_gaussian, weighted, mass, inside, top);
}

}  // namespace vfa::internal
