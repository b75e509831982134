#include "warp/dtw_cost.h"

// The lane vectors below are only ever used inside always-inline helpers of
// one ISA-specific function, so the ABI of passing them around does not
// matter.
#pragma GCC diagnostic ignored "-Wpsabi"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <numbers>
#include <span>
#include <string>

#include "motionsim/core/error.h"
#include "motionsim/skeleton/forward_kinematics.h"
#include "warp/fast_acos.h"

namespace motionsim::detail {
namespace {

#if defined(__x86_64__) || defined(__i386__)
#define MOTIONSIM_DTW_X86 1
#endif
#define MOTIONSIM_DTW_INLINE inline __attribute__((always_inline))
#define MOTIONSIM_DTW_LAMBDA_INLINE __attribute__((always_inline))

// kDtwLanes doubles, and the mask type their comparisons give. GCC vector
// extensions: the same source becomes one AVX-512 register, two AVX2
// registers or four SSE2 registers per operation, depending on the function
// it is inlined into.
typedef double Lanes __attribute__((vector_size(kDtwLanes * sizeof(double))));
typedef std::int64_t LaneMask __attribute__((vector_size(kDtwLanes * sizeof(double))));

constexpr double kAngularScale = 2.0 / std::numbers::pi;  // eq. 1: (2 / pi) acos

MOTIONSIM_DTW_INLINE Lanes load_lanes(const double* p) {
  Lanes v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
MOTIONSIM_DTW_INLINE void store_lanes(double* p, const Lanes& v) { std::memcpy(p, &v, sizeof v); }
MOTIONSIM_DTW_INLINE Lanes lane_sqrt(const Lanes& v) {
  Lanes r;
  for (int l = 0; l < kDtwLanes; ++l) r[l] = __builtin_sqrt(v[l]);  // one vector square root
  return r;
}

// |q_a . q_b| for unit quaternions, clamped against rounding above 1 (a NaN
// passes through: min(1, NaN) is NaN).
MOTIONSIM_DTW_INLINE Lanes abs_dot(const Lanes& a0, const Lanes& a1, const Lanes& a2,
                                   const Lanes& a3, const Lanes& b0, const Lanes& b1,
                                   const Lanes& b2, const Lanes& b3) {
  const Lanes dot = a0 * b0 + a1 * b1 + a2 * b2 + a3 * b3;
  const Lanes magnitude = (Lanes)((LaneMask)dot & 0x7fffffffffffffffLL);
  return 1.0 < magnitude ? 1.0 + Lanes{} : magnitude;
}

// acos of fast_acos.h in two halves: the argument reduction (dependent on
// x: z, T and T + O) and the polynomial. Splitting them into two loops keeps
// each loop's dependency chains short, which is what limits the speed.
MOTIONSIM_DTW_INLINE void acos_reduce(const Lanes& x, Lanes& z, Lanes& t, Lanes& offset) {
  const LaneMask big = x > 0.5;
  z = big ? 0.5 - 0.5 * x : x * x;
  const Lanes s = lane_sqrt(z);
  t = big ? s + s : -x;
  offset = big ? t : kAcosPio2 - x;
}
MOTIONSIM_DTW_INLINE Lanes acos_finish(const Lanes& z, const Lanes& t, const Lanes& offset) {
  return t * (z * asin_poly(z)) + offset;
}

// Accumulates one joint's term into the cell's sum: the first joint starts
// it (0 + v is v exactly), the last one also applies eq. 1's scale, in the
// same order of operations as summing first and scaling after.
MOTIONSIM_DTW_INLINE Lanes add_term(const Lanes& sum, const Lanes& term, bool last, bool angular) {
  const Lanes total = sum + term;
  return last && angular ? total * kAngularScale : total;
}

struct Tables {
  const double* input;  // component-major, see DtwCostTable
  std::size_t input_stride;
  const double* target;  // component-major, reversed, padded
  std::size_t target_stride;
  int target_pad;
  int n;
  int k;
};

// The skewed strip for the angular cost: lane r at step s is input frame
// row0 + r against target frame t0 + s - r, i.e. reversed target index
// n - 1 - t0 - s + r, contiguous in r. Joints go two at a time through the
// reduction loop (two independent chains per step keep the core busier),
// then one at a time, in order, through the polynomial and the sum.
MOTIONSIM_DTW_INLINE void angular_strip(const Tables& tb, int row0, int t0, int steps,
                                        double* out) {
  constexpr int kChunk = kDtwLanes * kDtwStripChunk;
  alignas(64) double zs[2][kChunk];
  alignas(64) double ts[2][kChunk];
  alignas(64) double os[2][kChunk];
  const std::size_t bs = tb.target_stride;
  for (int q0 = 0; q0 < tb.k; q0 += 2) {
    const int pair = std::min(2, tb.k - q0);
    Lanes a[2][4];
    const double* tg[2];
    for (int h = 0; h < pair; ++h) {
      const double* in = tb.input + static_cast<std::size_t>(4 * (q0 + h)) * tb.input_stride + row0;
      for (int c = 0; c < 4; ++c) a[h][c] = load_lanes(in + c * tb.input_stride);
      tg[h] =
          tb.target + static_cast<std::size_t>(4 * (q0 + h)) * bs + tb.target_pad + (tb.n - 1 - t0);
    }
    auto reduce = [&](int h, int s) MOTIONSIM_DTW_LAMBDA_INLINE {
      const double* b = tg[h] - s;
      const Lanes x = abs_dot(a[h][0], a[h][1], a[h][2], a[h][3], load_lanes(b), load_lanes(b + bs),
                              load_lanes(b + 2 * bs), load_lanes(b + 3 * bs));
      Lanes z, t, offset;
      acos_reduce(x, z, t, offset);
      store_lanes(zs[h] + kDtwLanes * s, z);
      store_lanes(ts[h] + kDtwLanes * s, t);
      store_lanes(os[h] + kDtwLanes * s, offset);
    };
    if (pair == 2) {
      for (int s = 0; s < steps; ++s) {
        reduce(0, s);
        reduce(1, s);
      }
    } else {
      for (int s = 0; s < steps; ++s) reduce(0, s);
    }
    for (int h = 0; h < pair; ++h) {
      const bool first = q0 + h == 0;
      const bool last = q0 + h + 1 == tb.k;
      for (int s = 0; s < steps; ++s) {
        const Lanes term =
            acos_finish(load_lanes(zs[h] + kDtwLanes * s), load_lanes(ts[h] + kDtwLanes * s),
                        load_lanes(os[h] + kDtwLanes * s));
        double* o = out + kDtwLanes * s;
        store_lanes(o, add_term(first ? Lanes{} : load_lanes(o), term, last, true));
      }
    }
  }
}

MOTIONSIM_DTW_INLINE Lanes position_term(const Lanes& ax, const Lanes& ay, const Lanes& az,
                                         const Lanes& bx, const Lanes& by, const Lanes& bz) {
  const Lanes dx = ax - bx;
  const Lanes dy = ay - by;
  const Lanes dz = az - bz;
  return lane_sqrt(dx * dx + dy * dy + dz * dz);
}

// Two joints per pass over the steps (independent chains), summed in joint
// order.
MOTIONSIM_DTW_INLINE void position_strip(const Tables& tb, int row0, int t0, int steps,
                                         double* out) {
  const std::size_t bs = tb.target_stride;
  for (int q0 = 0; q0 < tb.k; q0 += 2) {
    const int pair = std::min(2, tb.k - q0);
    Lanes a[2][3] = {};
    const double* tg[2] = {nullptr, nullptr};
    for (int h = 0; h < pair; ++h) {
      const double* in = tb.input + static_cast<std::size_t>(3 * (q0 + h)) * tb.input_stride + row0;
      for (int c = 0; c < 3; ++c) a[h][c] = load_lanes(in + c * tb.input_stride);
      tg[h] =
          tb.target + static_cast<std::size_t>(3 * (q0 + h)) * bs + tb.target_pad + (tb.n - 1 - t0);
    }
    const bool first = q0 == 0;
    auto term = [&](int h, int s) MOTIONSIM_DTW_LAMBDA_INLINE {
      const double* b = tg[h] - s;
      return position_term(a[h][0], a[h][1], a[h][2], load_lanes(b), load_lanes(b + bs),
                           load_lanes(b + 2 * bs));
    };
    if (pair == 2) {
      const bool last = q0 + 2 == tb.k;
      for (int s = 0; s < steps; ++s) {
        double* o = out + kDtwLanes * s;
        const Lanes t0_term = term(0, s);
        const Lanes t1_term = term(1, s);
        store_lanes(o, add_term(add_term(first ? Lanes{} : load_lanes(o), t0_term, false, false),
                                t1_term, last, false));
      }
    } else {
      for (int s = 0; s < steps; ++s) {
        double* o = out + kDtwLanes * s;
        store_lanes(o, add_term(first ? Lanes{} : load_lanes(o), term(0, s), true, false));
      }
    }
  }
}

// Arbitrary cells, kDtwLanes at a time: the same lane arithmetic as the
// strips, on lanes gathered from the tables.
MOTIONSIM_DTW_INLINE void cells(const Tables& tb, bool angular, const int* rows, const int* cols,
                                int count, double* out) {
  const int width = angular ? 4 : 3;
  for (int start = 0; start < count; start += kDtwLanes) {
    int row[kDtwLanes];
    int rev[kDtwLanes];
    for (int l = 0; l < kDtwLanes; ++l) {
      const int c = std::min(start + l, count - 1);
      row[l] = rows[c];
      rev[l] = tb.target_pad + (tb.n - 1 - cols[c]);
    }
    auto gather_input = [&](int q, int c, Lanes& v) {
      const double* p = tb.input + static_cast<std::size_t>(width * q + c) * tb.input_stride;
      for (int l = 0; l < kDtwLanes; ++l) v[l] = p[row[l]];
    };
    auto gather_target = [&](int q, int c, Lanes& v) {
      const double* p = tb.target + static_cast<std::size_t>(width * q + c) * tb.target_stride;
      for (int l = 0; l < kDtwLanes; ++l) v[l] = p[rev[l]];
    };
    Lanes sum{};
    for (int q = 0; q < tb.k; ++q) {
      Lanes a[4], b[4];
      for (int c = 0; c < width; ++c) {
        gather_input(q, c, a[c]);
        gather_target(q, c, b[c]);
      }
      const bool last = q + 1 == tb.k;
      if (angular) {
        Lanes z, t, offset;
        acos_reduce(abs_dot(a[0], a[1], a[2], a[3], b[0], b[1], b[2], b[3]), z, t, offset);
        sum = add_term(sum, acos_finish(z, t, offset), last, true);
      } else {
        sum = add_term(sum, position_term(a[0], a[1], a[2], b[0], b[1], b[2]), last, false);
      }
    }
    for (int l = 0; l < kDtwLanes && start + l < count; ++l) out[start + l] = sum[l];
  }
}

// Columns lo .. lo + count - 1 of one row, kDtwLanes at a time: the same
// lane arithmetic once more, the input frame in every lane and eight target
// frames (contiguous, reversed) across them.
MOTIONSIM_DTW_INLINE void row_cells(const Tables& tb, bool angular, int row, int lo, int count,
                                    double* out) {
  const int width = angular ? 4 : 3;
  for (int start = 0; start < count; start += kDtwLanes) {
    // Lane l holds column lo + start + 7 - l (the target is stored reversed).
    const int first_rev = tb.target_pad + (tb.n - 1 - (lo + start + kDtwLanes - 1));
    Lanes sum{};
    for (int q = 0; q < tb.k; ++q) {
      Lanes a[4] = {};
      Lanes b[4] = {};
      for (int c = 0; c < width; ++c) {
        a[c] = Lanes{} + tb.input[static_cast<std::size_t>(width * q + c) * tb.input_stride + row];
        b[c] = load_lanes(tb.target + static_cast<std::size_t>(width * q + c) * tb.target_stride +
                          first_rev);
      }
      const bool last = q + 1 == tb.k;
      if (angular) {
        Lanes z, t, offset;
        acos_reduce(abs_dot(a[0], a[1], a[2], a[3], b[0], b[1], b[2], b[3]), z, t, offset);
        sum = add_term(sum, acos_finish(z, t, offset), last, true);
      } else {
        sum = add_term(sum, position_term(a[0], a[1], a[2], b[0], b[1], b[2]), last, false);
      }
    }
    for (int l = 0; l < kDtwLanes; ++l) {
      const int k = start + kDtwLanes - 1 - l;
      if (k < count) out[k] = sum[l];
    }
  }
}

// One function per instruction set, each a full copy of the loops above.
void strip_baseline(const Tables& tb, bool angular, int row0, int t0, int steps, double* out) {
  angular ? angular_strip(tb, row0, t0, steps, out) : position_strip(tb, row0, t0, steps, out);
}
void cells_baseline(const Tables& tb, bool angular, const int* rows, const int* cols, int count,
                    double* out) {
  cells(tb, angular, rows, cols, count, out);
}
void row_baseline(const Tables& tb, bool angular, int row, int lo, int count, double* out) {
  row_cells(tb, angular, row, lo, count, out);
}
#ifdef MOTIONSIM_DTW_X86
__attribute__((target("avx2,fma"))) void strip_avx2(const Tables& tb, bool angular, int row0,
                                                    int t0, int steps, double* out) {
  angular ? angular_strip(tb, row0, t0, steps, out) : position_strip(tb, row0, t0, steps, out);
}
__attribute__((target("avx2,fma"))) void cells_avx2(const Tables& tb, bool angular, const int* rows,
                                                    const int* cols, int count, double* out) {
  cells(tb, angular, rows, cols, count, out);
}
__attribute__((target("avx2,fma"))) void row_avx2(const Tables& tb, bool angular, int row, int lo,
                                                  int count, double* out) {
  row_cells(tb, angular, row, lo, count, out);
}
__attribute__((target("avx512f,fma"))) void row_avx512(const Tables& tb, bool angular, int row,
                                                       int lo, int count, double* out) {
  row_cells(tb, angular, row, lo, count, out);
}
__attribute__((target("avx512f,fma"))) void strip_avx512(const Tables& tb, bool angular, int row0,
                                                         int t0, int steps, double* out) {
  angular ? angular_strip(tb, row0, t0, steps, out) : position_strip(tb, row0, t0, steps, out);
}
__attribute__((target("avx512f,fma"))) void cells_avx512(const Tables& tb, bool angular,
                                                         const int* rows, const int* cols,
                                                         int count, double* out) {
  cells(tb, angular, rows, cols, count, out);
}
#endif

void check_joints(const Motion& motion, std::span<const int> joints, int root, const char* which) {
  const int count = motion.joint_count();
  auto bad = [count](int j) { return j < 0 || j >= count; };
  if (bad(root))
    throw_invalid_argument(std::string("DTW root joint index out of range for the ") + which +
                           " clip");
  for (int j : joints) {
    if (bad(j)) {
      throw_invalid_argument(std::string("DTW joint index ") + std::to_string(j) +
                             " out of range for the " + which + " clip (" + std::to_string(count) +
                             " joints)");
    }
  }
}

[[noreturn]] void throw_not_finite(const char* what, const char* which, int frame,
                                   const Motion& motion, int joint) {
  throw Error(ErrorKind::kCorruptInput, std::string("DTW: ") + what + " of joint '" +
                                            motion.skeleton().name(joint) + "' is not finite in " +
                                            which + " frame " + std::to_string(frame));
}

}  // namespace

bool dtw_isa_available(DtwIsa isa) {
  switch (isa) {
    case DtwIsa::kBaseline:
      return true;
#ifdef MOTIONSIM_DTW_X86
    case DtwIsa::kAvx2:
      return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
    case DtwIsa::kAvx512:
      return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("fma");
#else
    case DtwIsa::kAvx2:
    case DtwIsa::kAvx512:
      return false;
#endif
  }
  return false;
}

DtwIsa best_dtw_isa() {
  static const DtwIsa best = dtw_isa_available(DtwIsa::kAvx512) ? DtwIsa::kAvx512
                             : dtw_isa_available(DtwIsa::kAvx2) ? DtwIsa::kAvx2
                                                                : DtwIsa::kBaseline;
  return best;
}

DtwCostTable::DtwCostTable(const Motion& input, const Motion& target, const JointPairing& joints,
                           DtwCost cost, DtwIsa isa)
    : cost_(cost), isa_(isa), m_(input.frame_count()), n_(target.frame_count()), k_(joints.size()) {
  if (k_ == 0 || joints.b.size() != joints.a.size())
    throw_invalid_argument("DTW needs at least one pair of joints");
  if (!dtw_isa_available(isa))
    throw_unsupported({}, "DTW: the requested instruction set is not available on this CPU");
  check_joints(input, joints.a, joints.root_a, "input");
  check_joints(target, joints.b, joints.root_b, "target");
  width_ = cost == DtwCost::kAngular ? 4 : 3;
  const std::size_t series = static_cast<std::size_t>(width_) * k_;
  input_stride_ = static_cast<std::size_t>(m_) + kDtwLanes;
  target_stride_ = static_cast<std::size_t>(n_) + 2 * DtwCostTable::kTargetPad;
  input_.assign(series * input_stride_, 0.0);
  target_.assign(series * target_stride_, 0.0);
  auto put_input = [this](int frame, int q, int c, double value) {
    input_[(static_cast<std::size_t>(q) * width_ + c) * input_stride_ + frame] = value;
  };
  auto put_target = [this](int frame, int q, int c, double value) {
    target_[(static_cast<std::size_t>(q) * width_ + c) * target_stride_ + kTargetPad +
            (n_ - 1 - frame)] = value;
  };
  if (cost == DtwCost::kAngular) {
    for (int f = 0; f < m_; ++f) {
      for (int q = 0; q < k_; ++q) {
        const Eigen::Vector4d v = input.rotation(f, joints.a[q]).normalized().coeffs();
        if (!v.allFinite()) throw_not_finite("the rotation", "input", f, input, joints.a[q]);
        for (int c = 0; c < 4; ++c) put_input(f, q, c, v[c]);
      }
    }
    for (int f = 0; f < n_; ++f) {
      for (int q = 0; q < k_; ++q) {
        const Eigen::Vector4d v = target.rotation(f, joints.b[q]).normalized().coeffs();
        if (!v.allFinite()) throw_not_finite("the rotation", "target", f, target, joints.b[q]);
        for (int c = 0; c < 4; ++c) put_target(f, q, c, v[c]);
      }
    }
    return;
  }
  std::vector<Eigen::Vector3d> positions(static_cast<std::size_t>(m_) * k_);
  compute_root_relative_positions(input, joints.root_a, joints.a, positions);
  for (int f = 0; f < m_; ++f) {
    for (int q = 0; q < k_; ++q) {
      const Eigen::Vector3d& p = positions[static_cast<std::size_t>(f) * k_ + q];
      if (!p.allFinite())
        throw_not_finite("the root-relative position", "input", f, input, joints.a[q]);
      for (int c = 0; c < 3; ++c) put_input(f, q, c, p[c]);
    }
  }
  positions.assign(static_cast<std::size_t>(n_) * k_, Eigen::Vector3d::Zero());
  compute_root_relative_positions(target, joints.root_b, joints.b, positions);
  for (int f = 0; f < n_; ++f) {
    for (int q = 0; q < k_; ++q) {
      const Eigen::Vector3d& p = positions[static_cast<std::size_t>(f) * k_ + q];
      if (!p.allFinite())
        throw_not_finite("the root-relative position", "target", f, target, joints.b[q]);
      for (int c = 0; c < 3; ++c) put_target(f, q, c, p[c]);
    }
  }
}

void DtwCostTable::fill_strip(int row0, int t0, int steps, double* out) const {
  const Tables tb{input_.data(), input_stride_, target_.data(), target_stride_, kTargetPad, n_, k_};
  const bool angular = cost_ == DtwCost::kAngular;
  switch (isa_) {
#ifdef MOTIONSIM_DTW_X86
    case DtwIsa::kAvx512:
      strip_avx512(tb, angular, row0, t0, steps, out);
      return;
    case DtwIsa::kAvx2:
      strip_avx2(tb, angular, row0, t0, steps, out);
      return;
#endif
    default:
      strip_baseline(tb, angular, row0, t0, steps, out);
  }
}

void DtwCostTable::fill_cells(const int* rows, const int* cols, int count, double* out) const {
  const Tables tb{input_.data(), input_stride_, target_.data(), target_stride_, kTargetPad, n_, k_};
  const bool angular = cost_ == DtwCost::kAngular;
  switch (isa_) {
#ifdef MOTIONSIM_DTW_X86
    case DtwIsa::kAvx512:
      cells_avx512(tb, angular, rows, cols, count, out);
      return;
    case DtwIsa::kAvx2:
      cells_avx2(tb, angular, rows, cols, count, out);
      return;
#endif
    default:
      cells_baseline(tb, angular, rows, cols, count, out);
  }
}

void DtwCostTable::fill_row(int row, int lo, int hi, double* out) const {
  const Tables tb{input_.data(), input_stride_, target_.data(), target_stride_, kTargetPad, n_, k_};
  const bool angular = cost_ == DtwCost::kAngular;
  const int count = hi - lo + 1;
  switch (isa_) {
#ifdef MOTIONSIM_DTW_X86
    case DtwIsa::kAvx512:
      row_avx512(tb, angular, row, lo, count, out);
      return;
    case DtwIsa::kAvx2:
      row_avx2(tb, angular, row, lo, count, out);
      return;
#endif
    default:
      row_baseline(tb, angular, row, lo, count, out);
  }
}

DtwTargetColumns::DtwTargetColumns(std::span<const double> values, int frames, int joints,
                                   DtwCost cost)
    : cost_(cost),
      isa_(best_dtw_isa()),
      n_(frames),
      k_(joints),
      width_(cost == DtwCost::kAngular ? 4 : 3) {
  if (k_ < 1 || n_ < 1) throw_invalid_argument("DTW needs at least one joint and one frame");
  if (values.size() != static_cast<std::size_t>(n_) * k_ * width_)
    throw_invalid_argument("DTW feature array of the wrong size");
  // The target laid out as DtwCostTable lays out its own (component-major,
  // reversed, padded), so that the same row kernels read it.
  stride_ = static_cast<std::size_t>(n_) + 2 * DtwCostTable::kTargetPad;
  target_.assign(static_cast<std::size_t>(width_) * k_ * stride_, 0.0);
  std::vector<double> frame(static_cast<std::size_t>(width_) * k_);
  for (int f = 0; f < n_; ++f) {
    prepare_cost_input(values.data() + static_cast<std::size_t>(f) * width_ * k_, k_, cost_,
                       frame.data());
    for (int q = 0; q < k_; ++q) {
      for (int c = 0; c < width_; ++c) {
        target_[(static_cast<std::size_t>(q) * width_ + c) * stride_ + DtwCostTable::kTargetPad +
                (n_ - 1 - f)] = frame[static_cast<std::size_t>(q) * width_ + c];
      }
    }
  }
}

void DtwTargetColumns::fill_row(const double* prepared_input, int lo, int hi, double* out) const {
  // One prepared input frame is an input table of one frame: stride 1, row 0.
  const Tables tb{prepared_input, 1, target_.data(), stride_, DtwCostTable::kTargetPad, n_, k_};
  const bool angular = cost_ == DtwCost::kAngular;
  const int count = hi - lo + 1;
  switch (isa_) {
#ifdef MOTIONSIM_DTW_X86
    case DtwIsa::kAvx512:
      row_avx512(tb, angular, 0, lo, count, out);
      return;
    case DtwIsa::kAvx2:
      row_avx2(tb, angular, 0, lo, count, out);
      return;
#endif
    default:
      row_baseline(tb, angular, 0, lo, count, out);
  }
}

void prepare_cost_input(const double* values, int joints, DtwCost cost, double* out) {
  if (cost == DtwCost::kAngular) {
    for (int q = 0; q < joints; ++q) {
      const double* v = values + 4 * q;
      // The same expression as DtwCostTable: Quaterniond::normalized().coeffs().
      const Eigen::Vector4d c = Eigen::Quaterniond(v[0], v[1], v[2], v[3]).normalized().coeffs();
      for (int i = 0; i < 4; ++i) out[4 * q + i] = c[i];
    }
    return;
  }
  for (int i = 0; i < 3 * joints; ++i) out[i] = values[i];
}

}  // namespace motionsim::detail
