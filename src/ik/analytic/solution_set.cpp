#include "solution_set.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>

#include "../../detail/fast_round.hpp"

namespace armkin::detail {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
/// Most copies of one joint kept (limits up to +-4 pi give 4).
constexpr int kMaxCopies = 4;

/// Calls copy(c) for each copy c = v + 2 pi m of one joint value within its limits, ascending;
/// when none is, for the one nearest the interval, and returns by how much it misses (> 0; else
/// 0). A continuous joint: the copy nearest the reference only.
template <class Copy>
double for_each_copy(double v, double lo, double hi, double ref, Copy&& copy) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) {
    copy(v + kTwoPi * round_even((ref - v) / kTwoPi));
    return 0.0;
  }
  int count = 0;
  for (double m = ceil_fast((lo - v) / kTwoPi); v + kTwoPi * m <= hi && count < kMaxCopies;
       ++m, ++count) {
    copy(v + kTwoPi * m);
  }
  if (count > 0) return 0.0;
  const double below = v + kTwoPi * floor_fast((lo - v) / kTwoPi);
  const double above = below + kTwoPi;
  const double excess_below = lo - below, excess_above = above - hi;
  copy(excess_below <= excess_above ? below : above);
  return std::min(excess_below, excess_above);
}

/// The copies of one joint value (for_each_copy's, in its order) and their excess.
struct JointCopies {
  double v[kMaxCopies];
  int count;
  double excess;
};

/// Filled in place: built on the stack and copied out, its 8-byte stores stall the 16-byte
/// loads of the copy (store forwarding fails; it was a seventh of a Cartesian path's time).
void joint_copies(double v, double lo, double hi, double ref, JointCopies& c) {
  c.count = 0;
  c.excess = for_each_copy(v, lo, hi, ref, [&](double copy) { c.v[c.count++] = copy; });
}

/// The copies of each joint of one branch, and the joint farthest outside its limits.
struct BranchCopies {
  JointCopies joint[6];
  int worst = -1;  ///< chain index; -1: every joint has a copy within its limits
  double worst_excess = 0.0;
};

void branch_copies(const PolishedBranch& b, const ChainJoints& joints, const double* ref,
                   BranchCopies& c) {
  c.worst = -1;
  c.worst_excess = 0.0;
  for (int i = 0; i < 6; ++i) {
    joint_copies(b.x[i], joints.lower[i], joints.upper[i], ref[i], c.joint[i]);
    if (c.joint[i].excess > c.worst_excess) c.worst_excess = c.joint[i].excess, c.worst = i;
  }
}

/// One joint's share of the squared distance to the reference.
double term(double q, double ref) { return (q - ref) * (q - ref); }

/// The squared distance, summed from joint 0 (the order write_all_solutions keeps).
double distance2(const double* q, const double* ref) {
  double d = 0.0;
  for (int j = 0; j < 6; ++j) d += term(q[j], ref[j]);
  return d;
}

/// Sort key of the order: invalid after valid, then the squared distance (non-negative, so its
/// bits order as integers); the invalid flag in the sign bit.
std::uint64_t rank(bool valid, double distance2) {
  return std::bit_cast<std::uint64_t>(distance2) | (valid ? 0u : std::uint64_t{1} << 63);
}

bool lexicographic_less(const double* a, const double* b) {
  for (int j = 0; j < 6; ++j) {
    if (a[j] != b[j]) return a[j] < b[j];
  }
  return false;
}

/// One solution: its rank and its code, the branch and each joint's copy (2 bits a joint, joint
/// 0 lowest, the branch above): codes order as the solutions were counted (branch by branch,
/// joint 0 fastest), the last tie-break.
struct Key {
  std::uint64_t rank;
  std::uint32_t code;
};
constexpr int kCopyBits = 2;
constexpr int kBranchShift = 6 * kCopyBits;
static_assert(kMaxCopies <= 1 << kCopyBits);

int copy_of(std::uint32_t code, int joint) {
  return static_cast<int>(code >> (kCopyBits * joint)) & ((1 << kCopyBits) - 1);
}

double distance_of(const Key& k) {
  return std::bit_cast<double>(k.rank & ~(std::uint64_t{1} << 63));
}

/// keys[0, n) in the order `before`, by insertion: a few compares each when nearly sorted.
template <class Before>
void insertion_sort(Key* keys, std::size_t n, Before&& before) {
  for (std::size_t i = 1; i < n; ++i) {
    const Key k = keys[i];
    if (!before(k, keys[i - 1])) continue;
    std::size_t j = i;
    do {
      keys[j] = keys[j - 1];
      --j;
    } while (j > 0 && before(k, keys[j - 1]));
    keys[j] = k;
  }
}

/// Up to this many keys an insertion sort orders them.
constexpr std::size_t kInsertionMax = 8;
/// A bucket of more keys than this (a very uneven spread of distances) gives the whole set to
/// std::sort: the insertion pass stays linear.
constexpr std::uint32_t kBucketMax = 16;

/// keys[0, n) (all valid or all invalid; distances within [lo, hi]) in the order `before`,
/// which must agree with the ranks; the result in keys or in tmp (returned). One pass of a
/// bucket sort on the distance scaled to about 2n buckets (monotone, so buckets never need
/// reordering), then an insertion pass with `before`, which only moves keys within a bucket:
/// branch-free but for a few keys (a comparison sort of a few hundred random keys is bound by
/// mispredicted branches, radix passes by their counters).
template <class Before>
const Key* sort_keys(Key* keys, Key* tmp, std::size_t n, double lo, double hi,
                     std::vector<std::uint32_t>& counts, Before&& before) {
  if (n <= kInsertionMax) {
    insertion_sort(keys, n, before);
    return keys;
  }
  const std::size_t m = 2 * std::bit_ceil(n);
  const double scale = static_cast<double>(m) / (hi - lo);
  if (!(scale <= 1e300)) {  // every distance equal (or within a few subnormals)
    std::sort(keys, keys + n, before);
    return keys;
  }
  // Monotone in the distance: (d - lo) * scale rounds monotonically, in [0, m (1 + eps)].
  auto bucket = [&](const Key& k) {
    const auto b = static_cast<std::size_t>(static_cast<std::int64_t>((distance_of(k) - lo) * scale));
    return std::min(b, m - 1);
  };
  if (counts.size() < m + 1) counts.resize(m + 1);
  std::uint32_t* c = counts.data();
  std::fill_n(c, m + 1, 0u);
  for (std::size_t i = 0; i < n; ++i) ++c[bucket(keys[i]) + 1];
  std::uint32_t biggest = 0;
  for (std::size_t b = 1; b <= m; ++b) {  // c[b]: where bucket b starts
    biggest = std::max(biggest, c[b]);
    c[b] += c[b - 1];
  }
  if (biggest > kBucketMax) {
    std::sort(keys, keys + n, before);
    return keys;
  }
  for (std::size_t i = 0; i < n; ++i) tmp[c[bucket(keys[i])]++] = keys[i];
  insertion_sort(tmp, n, before);
  return tmp;
}

/// Per-thread q storage of solutions dropped from a result, handed to the solutions of the next
/// one that grows (the count varies from target to target): no allocation once warm.
std::vector<Eigen::VectorXd>& spare_q() {
  thread_local std::vector<Eigen::VectorXd> spare;
  return spare;
}
/// The most spare vectors kept per thread.
constexpr std::size_t kMaxSpare = 4096;

/// out.resize(n), the storage of dropped solutions' q kept for the solutions added later.
void resize_keeping_storage(std::vector<IkSolution>& out, std::size_t n) {
  std::vector<Eigen::VectorXd>& spare = spare_q();
  if (n < out.size()) {
    for (std::size_t i = n; i < out.size() && spare.size() < kMaxSpare; ++i) {
      spare.push_back(std::move(out[i].q));
    }
    out.resize(n);
  } else if (n > out.size()) {
    std::size_t i = out.size();
    out.resize(n);
    for (; i < n && !spare.empty(); ++i) {
      out[i].q = std::move(spare.back());
      spare.pop_back();
    }
  }
}

/// What every copy of one branch shares.
void fill_branch(IkSolution& sol, const PolishedBranch& b, const BranchCopies& c,
                 const ChainJoints& joints) {
  sol.valid = c.worst < 0;
  sol.limit_joint = c.worst < 0 ? -1 : joints.q_index[c.worst];
  sol.limit_excess = c.worst_excess;
  sol.singular = b.singular;
  // A 2 pi copy reaches the same pose: the polished branch's residuals.
  sol.position_error = b.position_error;
  sol.orientation_error = b.orientation_error;
}

/// sol.q: base with the chain's joints set to q (chain order).
template <class ChainValue>
void fill_q(IkSolution& sol, ChainValue&& q, const ChainJoints& joints,
            const Eigen::VectorXd& base) {
  if (sol.q.size() != base.size()) sol.q.resize(base.size());
  double* out = sol.q.data();
  // Six joints are the whole chain: base has nothing else.
  if (base.size() != 6) std::copy(base.data(), base.data() + base.size(), out);
  for (int i = 0; i < 6; ++i) out[joints.q_index[i]] = q(i);
}

}  // namespace

void write_all_solutions(std::span<const PolishedBranch> branches, const ChainJoints& joints,
                         const double* ref, const Eigen::VectorXd& base,
                         std::vector<IkSolution>& out) {
  // Per-thread scratch, grown to the largest solve seen (no allocation once warm).
  thread_local std::vector<BranchCopies> copies;
  thread_local std::vector<Key> keys, tmp;
  thread_local std::vector<std::uint32_t> counts;
  copies.resize(branches.size());
  std::size_t n_valid = 0, total = 0;
  for (std::size_t b = 0; b < branches.size(); ++b) {
    branch_copies(branches[b], joints, ref, copies[b]);
    std::size_t combinations = 1;
    for (const JointCopies& j : copies[b].joint) combinations *= static_cast<std::size_t>(j.count);
    total += combinations;
    if (copies[b].worst < 0) n_valid += combinations;
  }
  if (keys.size() < total) keys.resize(total), tmp.resize(total);
  // Valid solutions from the front, invalid ones after them; each with its distance's range.
  Key* next[2] = {keys.data(), keys.data() + n_valid};
  double lo[2] = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  double hi[2] = {0.0, 0.0};
  for (std::size_t b = 0; b < branches.size(); ++b) {
    const BranchCopies& c = copies[b];
    const int invalid = c.worst < 0 ? 0 : 1;
    const std::uint64_t flag = rank(invalid == 0, 0.0);
    double t[6][kMaxCopies];
    int n[6];
    for (int i = 0; i < 6; ++i) {
      n[i] = c.joint[i].count;
      for (int k = 0; k < n[i]; ++k) t[i][k] = term(c.joint[i].v[k], ref[i]);
    }
    // The distance summed from joint 0, as distance2: the partial sums of joints 0-4 shared.
    Key* k = next[invalid];
    double l = lo[invalid], h = hi[invalid];
    const auto code_b = static_cast<std::uint32_t>(b << kBranchShift);
    for (std::uint32_t d0 = 0; d0 < static_cast<std::uint32_t>(n[0]); ++d0) {
      const double s0 = t[0][d0];
      for (std::uint32_t d1 = 0; d1 < static_cast<std::uint32_t>(n[1]); ++d1) {
        const double s1 = s0 + t[1][d1];
        for (std::uint32_t d2 = 0; d2 < static_cast<std::uint32_t>(n[2]); ++d2) {
          const double s2 = s1 + t[2][d2];
          for (std::uint32_t d3 = 0; d3 < static_cast<std::uint32_t>(n[3]); ++d3) {
            const double s3 = s2 + t[3][d3];
            for (std::uint32_t d4 = 0; d4 < static_cast<std::uint32_t>(n[4]); ++d4) {
              const double s4 = s3 + t[4][d4];
              const std::uint32_t code = code_b | d0 | d1 << 2 | d2 << 4 | d3 << 6 | d4 << 8;
              for (std::uint32_t d5 = 0; d5 < static_cast<std::uint32_t>(n[5]); ++d5) {
                const double s5 = s4 + t[5][d5];
                *k++ = {std::bit_cast<std::uint64_t>(s5) | flag, code | d5 << 10};
                l = std::min(l, s5);
                h = std::max(h, s5);
              }
            }
          }
        }
      }
    }
    next[invalid] = k;
    lo[invalid] = l;
    hi[invalid] = h;
  }
  auto before = [&](const Key& a, const Key& b) {
    if (a.rank != b.rank) return a.rank < b.rank;
    const BranchCopies& ca = copies[a.code >> kBranchShift];
    const BranchCopies& cb = copies[b.code >> kBranchShift];
    for (int j = 0; j < 6; ++j) {
      const double qa = ca.joint[j].v[copy_of(a.code, j)];
      const double qb = cb.joint[j].v[copy_of(b.code, j)];
      if (qa != qb) return qa < qb;
    }
    return a.code < b.code;
  };
  const std::size_t n_invalid = total - n_valid;
  const Key* sorted_valid =
      sort_keys(keys.data(), tmp.data(), n_valid, lo[0], hi[0], counts, before);
  const Key* sorted_invalid = sort_keys(keys.data() + n_valid, tmp.data() + n_valid, n_invalid,
                                        lo[1], hi[1], counts, before);
  resize_keeping_storage(out, total);
  for (std::size_t i = 0; i < total; ++i) {
    const Key& k = i < n_valid ? sorted_valid[i] : sorted_invalid[i - n_valid];
    const std::size_t b = k.code >> kBranchShift;
    const BranchCopies& c = copies[b];
    IkSolution& sol = out[i];
    fill_q(sol, [&](int j) { return c.joint[j].v[copy_of(k.code, j)]; }, joints, base);
    fill_branch(sol, branches[b], c, joints);
  }
}

void write_nearest_solution(std::span<const PolishedBranch> branches, const ChainJoints& joints,
                            const double* ref, const Eigen::VectorXd& base,
                            std::vector<IkSolution>& out) {
  // The distance is a sum over joints: each joint's nearest copy makes the branch's nearest
  // combination (ties to the smaller value, as the lexicographic order has it).
  double best_q[6] = {};
  std::uint64_t best_rank = ~std::uint64_t{0};
  std::size_t best = 0;
  for (std::size_t b = 0; b < branches.size(); ++b) {
    double q[6];
    bool valid = true;
    for (int i = 0; i < 6; ++i) {
      bool first = true;
      const double excess = for_each_copy(
          branches[b].x[i], joints.lower[i], joints.upper[i], ref[i], [&](double copy) {
            if (first || std::abs(copy - ref[i]) < std::abs(q[i] - ref[i])) {
              q[i] = copy;
            }
            first = false;
          });
      valid = valid && excess == 0.0;
    }
    const std::uint64_t r = rank(valid, distance2(q, ref));
    if (b == 0 || r < best_rank || (r == best_rank && lexicographic_less(q, best_q))) {
      best_rank = r;
      best = b;
      std::copy(q, q + 6, best_q);
    }
  }
  resize_keeping_storage(out, branches.empty() ? 0 : 1);
  if (!branches.empty()) {
    BranchCopies c;
    branch_copies(branches[best], joints, ref, c);
    fill_q(out[0], [&](int j) { return best_q[j]; }, joints, base);
    fill_branch(out[0], branches[best], c, joints);
  }
}

}  // namespace armkin::detail
