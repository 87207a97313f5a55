#pragma once
// Request bodies of the viewer's JSON API: parsed with limits on size and nesting, checked key by
// key, numbers required finite. Every failure throws armkin::Error with a sentence that says what
// was expected, what came and where ("fk: q[1] (theta2 [deg]): expected a number, got string").
#include <cstddef>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace armkin::cli {

/// Deepest nesting of JSON arrays and objects in `text`, counted outside strings, without parsing.
int json_nesting_depth(std::string_view text);

/// `body` as a JSON object whose keys all lie in `allowed` (not empty); throws Error prefixed by
/// `where` when it is longer than `max_bytes`, empty, nested deeper than `max_depth`, not JSON, not
/// an object, or has another key.
nlohmann::json parse_json_object(std::string_view body, std::string_view where,
                                 const std::set<std::string>& allowed, std::size_t max_bytes,
                                 int max_depth);

/// A JSON value as a finite double; throws Error naming `what` for anything else.
double json_finite_number(const nlohmann::json& value, const std::string& what);

/// The array at object[key], of exactly names.size() finite numbers (names label the entries in
/// messages); throws Error prefixed by `where`.
std::vector<double> json_number_array(const nlohmann::json& object, const std::string& key,
                                      const std::vector<std::string>& names,
                                      std::string_view where);

}  // namespace armkin::cli
