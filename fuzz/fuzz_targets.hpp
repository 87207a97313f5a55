#pragma once
// The fuzz targets of armkin: one function per entry point, fed the fuzzer's bytes. Each runs the
// entry point, lets armkin::Error (bad input, the documented answer) pass silently and checks the
// invariants of what came back; a broken invariant throws InvariantViolation. The libFuzzer
// programs (fuzz/libfuzzer_main.cpp) call them, and so does tests/test_fuzz_regressions.cpp,
// which replays every file of tests/fuzz_regressions/<target>/ and fuzz/corpus/<target>/.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace armkin::fuzz {

/// A broken invariant: a NaN in a result, a status that disagrees with its solutions, a budget
/// overrun, an exception other than armkin::Error. Deliberately not an armkin::Error.
class InvariantViolation : public std::logic_error {
 public:
  explicit InvariantViolation(const std::string& what) : std::logic_error(what) {}
};

/// Throws InvariantViolation("<what>") unless `condition` holds.
void expect(bool condition, std::string_view what);

/// load_urdf_string and inspect_urdf_string on the bytes as URDF text; a loaded model gets FK,
/// detect_rrp and a short NumericIk solve.
void fuzz_urdf(const std::uint8_t* data, std::size_t size);
/// parse_dh_table and make_dh_model on the bytes as a DH file; a model gets FK and detect_rrp.
void fuzz_dh(const std::uint8_t* data, std::size_t size);
/// CsvReader, split_csv_line, the number parsers and NumericCsvReader on the bytes as CSV.
void fuzz_csv(const std::uint8_t* data, std::size_t size);
/// RrpIk::solve and rrp_ik_batch with fuzzed parameters, targets and seeds (NaN, inf, huge,
/// denormal and boundary values); checks statuses, solutions and batch/scalar agreement.
void fuzz_rrp_ik(const std::uint8_t* data, std::size_t size);
/// NumericIk::solve on a few chains with fuzzed targets, weights, seeds and options; checks the
/// budgets, the statuses and that no result holds a NaN.
void fuzz_numeric_ik(const std::uint8_t* data, std::size_t size);
/// AnalyticIk (every solution, the nearest, tracking) on the UR5, UR5e and PUMA 560 DH arms,
/// exact or moved within the detection tolerance, with fuzzed targets and seeds; checks that every
/// solution reaches the target by FK, the nearest is the first of all, and determinism.
void fuzz_analytic_ik(const std::uint8_t* data, std::size_t size);
/// The JSON API of `armkin serve` (cli/api.hpp): a request routed by the first byte, its body
/// or query from the rest; checks status codes and that every body is JSON without NaN.
void fuzz_api(const std::uint8_t* data, std::size_t size);
/// URDF structure generated from the bytes (links, joints between any two of them, every joint
/// type, huge origins, deep nesting); checks that trees load and non-trees are refused by name.
void fuzz_urdf_tree(const std::uint8_t* data, std::size_t size);
/// armkin serve's HTTP layer on a loopback port: pipelined, chunked, slow and malformed requests;
/// checks the status lines and that a normal request is answered at once afterwards.
void fuzz_http(const std::uint8_t* data, std::size_t size);

/// One fuzz target: its name (the folder of its corpus and regression files) and function.
struct FuzzTarget {
  std::string name;
  void (*run)(const std::uint8_t* data, std::size_t size);
};

/// Every fuzz target, by name: urdf, dh, csv, rrp_ik, numeric_ik, analytic_ik, api, urdf_tree,
/// http.
const std::vector<FuzzTarget>& fuzz_targets();

}  // namespace armkin::fuzz
