#include "solution_set.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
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
double term(double q, double ref) {
  return (q - ref) * (q - ref);
}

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

/// One solution: its rank; its code, the branch and each joint's copy (2 bits a joint, joint 0
/// lowest, the branch above), so that codes order as the solutions were counted (branch by
/// branch, joint 0 fastest: the last tie-break); and its bucket of the sort.
struct Key {
  std::uint64_t rank;
  std::uint32_t code;
  std::uint32_t bucket;
};
constexpr int kCopyBits = 2;
constexpr int kBranchShift = 6 * kCopyBits;
static_assert(kMaxCopies <= 1 << kCopyBits);

int copy_of(std::uint32_t code, int joint) {
  return static_cast<int>(code >> (kCopyBits * joint)) & ((1 << kCopyBits) - 1);
}

/// keys[0, n) in the order `before` by insertion: a compare each when nearly sorted; std::sort
/// once the moves pass a few per key (a very uneven spread of the distances).
template <class Before>
void insertion_sort(Key* keys, std::size_t n, Before&& before) {
  std::size_t budget = 4 * n + 32;  // 32: any order of up to 8 keys
  for (std::size_t i = 1; i < n; ++i) {
    const Key k = keys[i];
    if (!before(k, keys[i - 1])) continue;
    std::size_t j = i;
    do {
      keys[j] = keys[j - 1];
      --j;
    } while (j > 0 && before(k, keys[j - 1]));
    keys[j] = k;
    if (i - j > budget) {
      std::sort(keys, keys + n, before);
      return;
    }
    budget -= i - j;
  }
}

/// c[b] += c[0] + ... + c[b - 1] for b < m (a multiple of 4), four at a time.
void prefix_sum(std::uint32_t* c, std::size_t m) {
  typedef std::uint32_t U4 __attribute__((vector_size(16)));
  const U4 zero = {0, 0, 0, 0};
  U4 carry = zero;
  for (std::size_t b = 0; b < m; b += 4) {
    U4 x;
    std::memcpy(&x, c + b, sizeof x);
    x += __builtin_shufflevector(zero, x, 0, 4, 5, 6);
    x += __builtin_shufflevector(zero, x, 0, 1, 4, 5);
    x += carry;
    std::memcpy(c + b, &x, sizeof x);
    carry = __builtin_shufflevector(x, x, 3, 3, 3, 3);
  }
}

/// The solutions of one group, the valid or the invalid ones, and how they are sorted: if
/// `buckets`, by one pass of a bucket sort on the distance scaled to about 2n buckets
/// (monotone: the buckets are in order), then by an insertion pass, which only moves keys
/// within a bucket. Branch-free but for a few keys: a comparison sort of a few hundred random
/// keys is bound by mispredicted branches, radix passes by their counters.
struct Group {
  Key* keys = nullptr;
  std::size_t n = 0;
  double lo = std::numeric_limits<double>::infinity();  ///< smallest distance
  double hi = 0.0;                                      ///< largest distance
  bool buckets = false;
  std::size_t m = 1;               ///< buckets
  double scale = 0.0;              ///< a distance's bucket: (d - lo) * scale, at most m - 1
  std::uint32_t* count = nullptr;  ///< count[b + 1]: keys in bucket b
};

/// Up to this many keys an insertion sort orders them.
constexpr std::size_t kInsertionMax = 8;

void plan_buckets(Group& g) {
  const std::size_t m = 2 * std::bit_ceil(g.n);
  const double scale = static_cast<double>(m) / (g.hi - g.lo);
  // Not when every distance is equal (or equal within a few subnormals).
  g.buckets = g.n > kInsertionMax && scale <= 1e300;
  g.m = g.buckets ? m : 1;
  g.scale = g.buckets ? scale : 0.0;
}

/// The group's keys in the order `before` (which must agree with the ranks), in g.keys or in
/// tmp (returned).
template <class Before>
const Key* sort_group(const Group& g, Key* tmp, Before&& before) {
  if (!g.buckets) {
    insertion_sort(g.keys, g.n, before);
    return g.keys;
  }
  prefix_sum(g.count, g.m);  // count[b]: where bucket b starts
  for (std::size_t i = 0; i < g.n; ++i) tmp[g.count[g.keys[i].bucket]++] = g.keys[i];
  insertion_sort(tmp, g.n, before);
  return tmp;
}

/// Where the chain's joints go in q, two at a time: chain joints 2p and 2p + 1 to q[slot[p]]
/// and q[slot[p] + 1] (swapped: the other way round) when `adjacent` (every pair neighbours).
struct PairSlots {
  int slot[3];
  bool swapped[3];
  bool adjacent;
};

PairSlots pair_slots(const int* q_index) {
  PairSlots s{};
  s.adjacent = true;
  for (int p = 0; p < 3; ++p) {
    const int a = q_index[2 * p], b = q_index[2 * p + 1];
    s.slot[p] = std::min(a, b);
    s.swapped[p] = b < a;
    s.adjacent = s.adjacent && std::abs(a - b) == 1;
  }
  return s;
}

/// What every copy of one branch shares in its solutions.
struct Shared {
  bool valid;
  int limit_joint;
  double limit_excess;
  bool singular;
  double position_error, orientation_error;
};

/// One branch's copies, each copy's share of the distance, and its combinations' range of
/// distances: each joint's nearest copies make the smallest (summed in the same order, and
/// rounding is monotone), the farthest the largest. With adjacent pair slots, pair[p][code's
/// bits of the pair] holds the two q values of chain joints 2p and 2p + 1, in q order.
struct BranchPlan {
  BranchCopies c;
  double t[6][kMaxCopies];
  double nearest, farthest;
  std::size_t combinations;
  Shared shared;
  double pair[3][1 << (2 * kCopyBits)][2];
};

void plan_branch(const PolishedBranch& b, const ChainJoints& joints, const double* ref,
                 const PairSlots& slots, BranchPlan& p) {
  branch_copies(b, joints, ref, p.c);
  p.combinations = 1;
  p.nearest = 0.0;
  p.farthest = 0.0;
  for (int i = 0; i < 6; ++i) {
    const JointCopies& j = p.c.joint[i];
    p.combinations *= static_cast<std::size_t>(j.count);
    double near = std::numeric_limits<double>::infinity(), far = 0.0;
    for (int k = 0; k < j.count; ++k) {
      p.t[i][k] = term(j.v[k], ref[i]);
      near = std::min(near, p.t[i][k]);
      far = std::max(far, p.t[i][k]);
    }
    p.nearest += near;
    p.farthest += far;
  }
  const bool valid = p.c.worst < 0;
  // A 2 pi copy reaches the same pose: the polished branch's residuals.
  p.shared = {valid,
              valid ? -1 : joints.q_index[p.c.worst],
              p.c.worst_excess,
              b.singular,
              b.position_error,
              b.orientation_error};
  if (!slots.adjacent) return;
  for (int q = 0; q < 3; ++q) {
    const JointCopies& lo = p.c.joint[2 * q];
    const JointCopies& hi = p.c.joint[2 * q + 1];
    const int s = slots.swapped[q] ? 1 : 0;
    for (int a = 0; a < lo.count; ++a) {
      for (int h = 0; h < hi.count; ++h) {
        double* v = p.pair[q][a | h << kCopyBits];
        v[s] = lo.v[a];
        v[1 - s] = hi.v[h];
      }
    }
  }
}

/// Every combination of branch `b`'s copies into g (keys, buckets and their counts), its
/// distance summed from joint 0 as distance2 (the partial sums of joints 0-4 shared).
void write_keys(const BranchPlan& p, std::size_t b, Group& g) {
  const std::uint64_t flag = rank(p.c.worst < 0, 0.0);
  const auto code_b = static_cast<std::uint32_t>(b << kBranchShift);
  std::uint32_t n[6];
  for (int i = 0; i < 6; ++i) n[i] = static_cast<std::uint32_t>(p.c.joint[i].count);
  Key* k = g.keys + g.n;
  const double lo = g.lo, scale = g.scale;
  const auto last = static_cast<std::int64_t>(g.m - 1);
  const auto last_bucket = static_cast<double>(last);
  std::uint32_t* count = g.count;
  for (std::uint32_t d0 = 0; d0 < n[0]; ++d0) {
    const double s0 = p.t[0][d0];
    for (std::uint32_t d1 = 0; d1 < n[1]; ++d1) {
      const double s1 = s0 + p.t[1][d1];
      for (std::uint32_t d2 = 0; d2 < n[2]; ++d2) {
        const double s2 = s1 + p.t[2][d2];
        for (std::uint32_t d3 = 0; d3 < n[3]; ++d3) {
          const double s3 = s2 + p.t[3][d3];
          for (std::uint32_t d4 = 0; d4 < n[4]; ++d4) {
            const double s4 = s3 + p.t[4][d4];
            const std::uint32_t code = code_b | d0 | d1 << kCopyBits | d2 << 2 * kCopyBits |
                                       d3 << 3 * kCopyBits | d4 << 4 * kCopyBits;
            for (std::uint32_t d5 = 0; d5 < n[5]; ++d5) {
              const double s5 = s4 + p.t[5][d5];
              // Monotone in the distance: (s5 - lo) * scale rounds monotonically (>= 0; the
              // last bucket also takes the rounding above m - 1, and NaN).
              const double f = (s5 - lo) * scale;
              const std::int64_t bucket = f < last_bucket ? static_cast<std::int64_t>(f) : last;
              *k++ = {std::bit_cast<std::uint64_t>(s5) | flag, code | d5 << 5 * kCopyBits,
                      static_cast<std::uint32_t>(bucket)};
              ++count[bucket + 1];
            }
          }
        }
      }
    }
  }
  g.n += p.combinations;
}

/// Per-thread q storage of solutions dropped from a result, handed to the solutions of the next
/// one that grows (the count varies from target to target): no allocation once warm. The
/// first `live` hold storage; the others are empty, kept so that none is freed.
struct SpareQ {
  std::vector<Eigen::VectorXd> q;
  std::size_t live = 0;
};
/// The most spare vectors kept per thread.
constexpr std::size_t kMaxSpare = 4096;

/// out.resize(n), the storage of dropped solutions' q kept for the solutions added later.
void resize_keeping_storage(std::vector<IkSolution>& out, std::size_t n) {
  thread_local SpareQ spare;
  // Room for every spare vector at the thread's first call (64 KB): the first result that
  // shrinks (say, the nearest solution after every solution) then allocates nothing.
  if (spare.q.capacity() < kMaxSpare) spare.q.reserve(kMaxSpare);
  if (n < out.size()) {
    for (std::size_t i = n; i < out.size() && spare.live < kMaxSpare; ++i) {
      if (spare.live == spare.q.size()) spare.q.emplace_back();
      spare.q[spare.live++].swap(out[i].q);
    }
    out.resize(n);
  } else if (n > out.size()) {
    std::size_t i = out.size();
    out.resize(n);
    for (; i < n && spare.live > 0; ++i) out[i].q.swap(spare.q[--spare.live]);
  }
}

/// What every copy of one branch shares.
void fill_shared(IkSolution& sol, const Shared& s) {
  sol.valid = s.valid;
  sol.limit_joint = s.limit_joint;
  sol.limit_excess = s.limit_excess;
  sol.singular = s.singular;
  sol.position_error = s.position_error;
  sol.orientation_error = s.orientation_error;
}

/// sol.q: base with the chain's joints (q_index) set to q(i) (chain order).
template <class ChainValue>
void fill_q(IkSolution& sol, ChainValue&& q, const int* q_index, const Eigen::VectorXd& base) {
  if (sol.q.size() != base.size()) sol.q.resize(base.size());
  double* out = sol.q.data();
  // Six joints are the whole chain: base has nothing else.
  if (base.size() != 6) std::copy(base.data(), base.data() + base.size(), out);
  for (int i = 0; i < 6; ++i) out[q_index[i]] = q(i);
}

/// The solutions of the sorted keys[0, n) into sol[0, n). kPairs: the slots are adjacent, two
/// joints a store from the branches' pair tables.
template <bool kPairs>
void fill_solutions(const Key* keys, std::size_t n, const BranchPlan* plan, const int* q_index,
                    const PairSlots& slots, const Eigen::VectorXd& base, IkSolution* sol) {
  const Eigen::Index dof = base.size();
  const bool copy_base = dof != 6;  // six joints are the whole chain: base has nothing else
  const int slot[3] = {slots.slot[0], slots.slot[1], slots.slot[2]};  // not reloaded per store
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t code = keys[i].code;
    const BranchPlan& p = plan[code >> kBranchShift];
    IkSolution& s = sol[i];
    if (s.q.size() != dof) s.q.resize(dof);
    double* q = s.q.data();
    if (copy_base) std::copy(base.data(), base.data() + dof, q);
    if constexpr (kPairs) {
      for (int k = 0; k < 3; ++k) {
        const int bits = static_cast<int>(code >> (2 * kCopyBits * k)) & ((1 << 2 * kCopyBits) - 1);
        std::memcpy(q + slot[k], p.pair[k][bits], 2 * sizeof(double));
      }
    } else {
      for (int j = 0; j < 6; ++j) q[q_index[j]] = p.c.joint[j].v[copy_of(code, j)];
    }
    fill_shared(s, p.shared);
  }
}

}  // namespace

void write_all_solutions(std::span<const PolishedBranch> branches, const ChainJoints& joints,
                         const double* ref, const Eigen::VectorXd& base,
                         std::vector<IkSolution>& out) {
  // Per-thread scratch, grown to the largest solve seen (no allocation once warm).
  thread_local std::vector<BranchPlan> plans;
  thread_local std::vector<Key> keys, tmp;
  thread_local std::vector<std::uint32_t> counts;
  // Grown only: resizing down and up again would value-initialise the plans.
  if (plans.size() < branches.size()) plans.resize(branches.size());
  const PairSlots slots = pair_slots(joints.q_index);
  Group groups[2];  // valid, invalid
  for (std::size_t b = 0; b < branches.size(); ++b) {
    BranchPlan& p = plans[b];
    plan_branch(branches[b], joints, ref, slots, p);
    Group& g = groups[p.c.worst < 0 ? 0 : 1];
    g.n += p.combinations;
    g.lo = std::min(g.lo, p.nearest);
    g.hi = std::max(g.hi, p.farthest);
  }
  const std::size_t n_valid = groups[0].n, total = n_valid + groups[1].n;
  for (Group& g : groups) plan_buckets(g);
  if (keys.size() < total) keys.resize(total), tmp.resize(total);
  const std::size_t n_counts = groups[0].m + groups[1].m + 2;
  if (counts.size() < n_counts) counts.resize(n_counts);
  std::fill_n(counts.data(), n_counts, 0u);
  groups[0].keys = keys.data();
  groups[1].keys = keys.data() + n_valid;
  groups[0].count = counts.data();
  groups[1].count = counts.data() + groups[0].m + 1;
  for (Group& g : groups) g.n = 0;  // counted again as written
  for (std::size_t b = 0; b < branches.size(); ++b) {
    write_keys(plans[b], b, groups[plans[b].c.worst < 0 ? 0 : 1]);
  }

  const BranchPlan* plan = plans.data();
  auto before = [plan](const Key& a, const Key& b) {
    if (a.rank != b.rank) return a.rank < b.rank;
    const BranchCopies& ca = plan[a.code >> kBranchShift].c;
    const BranchCopies& cb = plan[b.code >> kBranchShift].c;
    for (int j = 0; j < 6; ++j) {
      const double qa = ca.joint[j].v[copy_of(a.code, j)];
      const double qb = cb.joint[j].v[copy_of(b.code, j)];
      if (qa != qb) return qa < qb;
    }
    return a.code < b.code;
  };
  const Key* sorted[2] = {sort_group(groups[0], tmp.data(), before),
                          sort_group(groups[1], tmp.data() + n_valid, before)};

  resize_keeping_storage(out, total);
  int q_index[6];
  std::copy(joints.q_index, joints.q_index + 6, q_index);
  IkSolution* sol = out.data();
  if (slots.adjacent) {
    fill_solutions<true>(sorted[0], n_valid, plan, q_index, slots, base, sol);
    fill_solutions<true>(sorted[1], total - n_valid, plan, q_index, slots, base, sol + n_valid);
  } else {
    fill_solutions<false>(sorted[0], n_valid, plan, q_index, slots, base, sol);
    fill_solutions<false>(sorted[1], total - n_valid, plan, q_index, slots, base, sol + n_valid);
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
    const auto chain_q = [&](int j) { return best_q[j]; };
    fill_q(out[0], chain_q, joints.q_index, base);
    const bool valid = c.worst < 0;
    fill_shared(out[0], {valid, valid ? -1 : joints.q_index[c.worst], c.worst_excess,
                         branches[best].singular, branches[best].position_error,
                         branches[best].orientation_error});
  }
}

}  // namespace armkin::detail
