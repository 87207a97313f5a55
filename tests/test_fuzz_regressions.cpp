// Replays every input that ever broke a fuzz target (tests/fuzz_regressions/<target>/) and the
// seed corpora (fuzz/corpus/<target>/) through the same entry points as the libFuzzer programs:
// each must run without a broken invariant or an escaping exception.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "armkin/ik/rrp.hpp"
#include "entry/ik_checks.hpp"
#include "fuzz_targets.hpp"

namespace armkin {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> files_in(const fs::path& dir) {
  std::vector<fs::path> files;
  if (!fs::is_directory(dir)) return files;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.is_regular_file() && entry.path().filename().string().front() != '.' &&
        entry.path().filename() != "README.md") {
      files.push_back(entry.path());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::string read_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// Runs `target` on every file of `dir`; returns how many there were.
int replay(const fuzz::FuzzTarget& target, const fs::path& dir) {
  int count = 0;
  for (const fs::path& file : files_in(dir)) {
    const std::string bytes = read_bytes(file);
    SCOPED_TRACE(file.string());
    try {
      target.run(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
    } catch (const std::exception& e) {
      ADD_FAILURE() << target.name << " on " << file << ": " << e.what();
    }
    ++count;
  }
  return count;
}

const fs::path kSource = ARMKIN_SOURCE_DIR;

TEST(FuzzRegressions, EveryRegressionInputRunsClean) {
  // Every folder names a fuzz target; each holds at least one input.
  std::set<std::string> names;
  for (const auto& target : fuzz::fuzz_targets()) names.insert(target.name);
  for (const auto& entry : fs::directory_iterator(kSource / "tests" / "fuzz_regressions")) {
    if (!entry.is_directory()) continue;
    EXPECT_EQ(names.count(entry.path().filename().string()), 1u)
        << entry.path() << " is not a fuzz target's folder";
  }
  int total = 0;
  for (const auto& target : fuzz::fuzz_targets()) {
    total += replay(target, kSource / "tests" / "fuzz_regressions" / target.name);
  }
  EXPECT_GT(total, 0);
}

TEST(FuzzRegressions, SeedCorporaRunClean) {
  for (const auto& target : fuzz::fuzz_targets()) {
    EXPECT_GT(replay(target, kSource / "fuzz" / "corpus" / target.name), 0)
        << "fuzz/corpus/" << target.name << " has no seed input";
  }
}

TEST(FuzzRegressions, EmptyAndTinyInputsRunClean) {
  for (const auto& target : fuzz::fuzz_targets()) {
    SCOPED_TRACE(target.name);
    for (const std::string& bytes :
         {std::string(), std::string(1, '\0'), std::string(64, '\xff'), std::string(64, '\0')}) {
      EXPECT_NO_THROW(
          target.run(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()));
    }
  }
}

// The invariant checks are not vacuous: results that break one are caught.
TEST(FuzzRegressions, InvariantChecksCatchBrokenResults) {
  IkResult good;
  good.status = IkStatus::solved;
  good.solutions.push_back({Eigen::Vector3d(0.1, 0.2, 0.3), true, 0.0, 0.0});
  EXPECT_NO_THROW(fuzz::check_ik_result(good, 3));

  IkResult nan_q = good;
  nan_q.solutions[0].q[1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(fuzz::check_ik_result(nan_q, 3), fuzz::InvariantViolation);
  IkResult invalid_first = good;
  invalid_first.solutions[0].valid = false;
  EXPECT_THROW(fuzz::check_ik_result(invalid_first, 3), fuzz::InvariantViolation);
  IkResult nan_message = good;
  nan_message.message = "error nan mm";
  EXPECT_THROW(fuzz::check_ik_result(nan_message, 3), fuzz::InvariantViolation);
  IkResult unreachable;
  unreachable.status = IkStatus::unreachable;
  unreachable.message = "far";
  EXPECT_THROW(fuzz::check_ik_result(unreachable, 3), fuzz::InvariantViolation);  // no distance

  // The RRP check recomputes FK: a "solution" that misses the target is caught.
  const RrpIk ik(RrpParameters{});
  const Eigen::Vector3d target(0.1, 0.3, 0.5);
  IkResult r = ik.solve(target);
  EXPECT_NO_THROW(fuzz::check_rrp_result(ik, r, target));
  r.solutions[0].q[2] += 1e-3;
  EXPECT_THROW(fuzz::check_rrp_result(ik, r, target), fuzz::InvariantViolation);
}

}  // namespace
}  // namespace armkin
