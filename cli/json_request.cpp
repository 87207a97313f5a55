#include "json_request.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>

#include "armkin/error.hpp"
#include "armkin/message_text.hpp"

namespace armkin::cli {

using nlohmann::json;

int json_nesting_depth(std::string_view text) {
  int depth = 0, deepest = 0;
  bool in_string = false, escaped = false;
  for (const char c : text) {
    if (in_string) {
      if (escaped)
        escaped = false;
      else if (c == '\\')
        escaped = true;
      else if (c == '"')
        in_string = false;
      continue;
    }
    if (c == '"')
      in_string = true;
    else if (c == '[' || c == '{')
      deepest = std::max(deepest, ++depth);
    else if (c == ']' || c == '}')
      --depth;
  }
  return deepest;
}

namespace {

/// The message of a nlohmann exception without its "[json.exception.parse_error.101] " prefix.
std::string json_message(const std::exception& e) {
  std::string text = e.what();
  if (!text.empty() && text.front() == '[') {
    const size_t end = text.find("] ");
    if (end != std::string::npos) text.erase(0, end + 2);
  }
  return text;
}

}  // namespace

json parse_json_object(std::string_view body, std::string_view where,
                       const std::set<std::string>& allowed, size_t max_bytes, int max_depth) {
  if (body.size() > max_bytes) {
    throw Error(fmt::format("{}: the request body has {} bytes; at most {} are accepted", where,
                            body.size(), max_bytes));
  }
  if (body.find_first_not_of(" \t\r\n") == std::string_view::npos) {
    throw Error(fmt::format("{}: the request body is empty; expected a JSON object", where));
  }
  const int depth = json_nesting_depth(body);
  if (depth > max_depth) {
    throw Error(
        fmt::format("{}: the request body nests arrays and objects {} deep; at most {} "
                    "levels are accepted",
                    where, depth, max_depth));
  }
  json value;
  // The keys of each open object, to refuse one given twice (nlohmann would keep the last).
  std::vector<std::set<std::string>> open_objects;
  std::string duplicate;
  const json::parser_callback_t check_keys = [&](int, json::parse_event_t event, json& parsed) {
    if (event == json::parse_event_t::object_start) {
      open_objects.emplace_back();
    } else if (event == json::parse_event_t::object_end && !open_objects.empty()) {
      open_objects.pop_back();
    } else if (event == json::parse_event_t::key && !open_objects.empty() &&
               !open_objects.back().insert(parsed.get<std::string>()).second && duplicate.empty()) {
      duplicate = parsed.get<std::string>();
    }
    return true;
  };
  try {
    value = json::parse(body.begin(), body.end(), check_keys);
  } catch (const json::exception& e) {
    throw Error(fmt::format("{}: the request body is not valid JSON: {}", where, json_message(e)));
  }
  if (!duplicate.empty()) {
    throw Error(fmt::format("{}: key '{}' is given twice: expected each key once", where,
                            printable(duplicate)));
  }
  if (!value.is_object()) {
    throw Error(fmt::format("{}: expected a JSON object such as {{\"{}\": [...]}}, got {}", where,
                            *allowed.begin(), value.type_name()));
  }
  for (const auto& item : value.items()) {
    if (allowed.count(item.key()) == 0) {
      throw Error(fmt::format("{}: unknown key '{}': expected {}", where, printable(item.key()),
                              fmt::join(allowed, ", ")));
    }
  }
  return value;
}

double json_finite_number(const json& value, const std::string& what) {
  if (!value.is_number()) {
    std::string shown = value.dump(-1, ' ', false, json::error_handler_t::replace);
    if (shown.size() > 40) shown = shown.substr(0, 37) + "...";
    throw Error(fmt::format("{}: expected a number, got {} {}", what, value.type_name(), shown));
  }
  const double x = value.get<double>();
  if (!std::isfinite(x)) throw Error(fmt::format("{}: expected a finite number, got {}", what, x));
  return x;
}

std::vector<double> json_number_array(const json& object, const std::string& key,
                                      const std::vector<std::string>& names,
                                      std::string_view where) {
  const json& value = object.at(key);
  if (!value.is_array() || value.size() != names.size()) {
    throw Error(fmt::format("{}: '{}' must be an array of {} numbers ({}), got {}", where, key,
                            names.size(), fmt::join(names, ", "),
                            value.is_array() ? fmt::format("{} values", value.size())
                                             : std::string(value.type_name())));
  }
  std::vector<double> out;
  for (size_t i = 0; i < names.size(); ++i) {
    out.push_back(
        json_finite_number(value[i], fmt::format("{}: {}[{}] ({})", where, key, i, names[i])));
  }
  return out;
}

}  // namespace armkin::cli
