#include "solution_set.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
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

double distance2(const double* q, const double* ref) {
  double d = 0.0;
  for (int j = 0; j < 6; ++j) d += (q[j] - ref[j]) * (q[j] - ref[j]);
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

/// One solution's place in the order: rank, then (on equal ranks) its joint values.
struct Key {
  std::uint64_t rank;
  std::uint32_t index;
};

/// Up to this many solutions std::sort orders them; more (the UR family's +-2 pi copies: ~220)
/// go through radix_sort, 1.6x faster there.
constexpr std::size_t kComparisonSortMax = 64;

/// keys in the order `before`, which must agree with the ranks: radix passes on the rank's top
/// 32 bits (branch-free: a comparison sort of a few hundred random keys is bound by mispredicted
/// branches), then an insertion pass with `before`, which only moves the rare keys that share
/// those bits.
template <class Before>
void radix_sort(std::vector<Key>& keys, Before&& before) {
  thread_local std::vector<Key> scratch;
  scratch.resize(keys.size());
  for (int shift = 32; shift < 64; shift += 8) {
    std::uint32_t count[257] = {};
    for (const Key& k : keys) ++count[((k.rank >> shift) & 0xff) + 1];
    if (count[((keys.front().rank >> shift) & 0xff) + 1] == keys.size()) continue;  // one digit
    for (int d = 0; d < 256; ++d) count[d + 1] += count[d];
    for (const Key& k : keys) scratch[count[(k.rank >> shift) & 0xff]++] = k;
    keys.swap(scratch);
  }
  for (std::size_t i = 1; i < keys.size(); ++i) {
    const Key k = keys[i];
    std::size_t j = i;
    for (; j > 0 && before(k, keys[j - 1]); --j) keys[j] = keys[j - 1];
    keys[j] = k;
  }
}

void fill(IkSolution& sol, const double* q, const PolishedBranch& b, const BranchCopies& c,
          const ChainJoints& joints, const Eigen::VectorXd& base) {
  sol.q = base;
  for (int i = 0; i < 6; ++i) sol.q[joints.q_index[i]] = q[i];
  sol.valid = c.worst < 0;
  sol.limit_joint = c.worst < 0 ? -1 : joints.q_index[c.worst];
  sol.limit_excess = c.worst_excess;
  sol.singular = b.singular;
  // A 2 pi copy reaches the same pose: the polished branch's residuals.
  sol.position_error = b.position_error;
  sol.orientation_error = b.orientation_error;
}

}  // namespace

void write_all_solutions(std::span<const PolishedBranch> branches, const ChainJoints& joints,
                         const double* ref, const Eigen::VectorXd& base,
                         std::vector<IkSolution>& out) {
  struct Entry {
    double q[6];
    int branch;
  };
  // Per-thread scratch, grown to the largest solve seen (no allocation once warm).
  thread_local std::vector<Entry> entries;
  thread_local std::vector<Key> keys;
  thread_local std::vector<BranchCopies> copies;
  copies.resize(branches.size());
  std::size_t total = 0;
  for (std::size_t b = 0; b < branches.size(); ++b) {
    branch_copies(branches[b], joints, ref, copies[b]);
    std::size_t combinations = 1;
    for (const JointCopies& j : copies[b].joint) combinations *= static_cast<std::size_t>(j.count);
    total += combinations;
  }
  entries.resize(total);
  keys.resize(total);
  std::uint32_t n = 0;
  for (std::size_t b = 0; b < branches.size(); ++b) {
    const BranchCopies& c = copies[b];
    int index[6] = {0, 0, 0, 0, 0, 0};
    while (true) {  // every combination, joint 0 fastest
      Entry& e = entries[n];
      e.branch = static_cast<int>(b);
      for (int i = 0; i < 6; ++i) e.q[i] = c.joint[i].v[index[i]];
      keys[n] = {rank(c.worst < 0, distance2(e.q, ref)), n};
      ++n;
      int j = 0;
      while (j < 6 && ++index[j] == c.joint[j].count) index[j++] = 0;
      if (j == 6) break;
    }
  }
  auto before = [&](const Key& a, const Key& b) {
    if (a.rank != b.rank) return a.rank < b.rank;
    const double* qa = entries[a.index].q;
    const double* qb = entries[b.index].q;
    if (lexicographic_less(qa, qb)) return true;
    if (lexicographic_less(qb, qa)) return false;
    return a.index < b.index;
  };
  if (keys.size() <= kComparisonSortMax) {
    std::sort(keys.begin(), keys.end(), before);
  } else {
    radix_sort(keys, before);
  }
  out.resize(keys.size());
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const Entry& e = entries[keys[i].index];
    const auto b = static_cast<std::size_t>(e.branch);
    fill(out[i], e.q, branches[b], copies[b], joints, base);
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
  out.resize(branches.empty() ? 0 : 1);
  if (!branches.empty()) {
    BranchCopies c;
    branch_copies(branches[best], joints, ref, c);
    fill(out[0], best_q, branches[best], c, joints, base);
  }
}

}  // namespace armkin::detail
