// Fuzz target "api": the JSON API of `armkin serve` (cli/api.hpp) over the RRP arm (closed-form
// IK) and the UR5 (no IK solver), in mm/deg and m/rad: a request chosen by the first bytes, its
// body or query string from the rest (a trajectory plan's body too).
#include "api.hpp"

#include <fmt/format.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "../fuzz_input.hpp"
#include "../fuzz_targets.hpp"

namespace armkin::fuzz {

namespace {

using nlohmann::json;

const std::vector<cli::ViewerApi>& apis() {
  static const std::vector<cli::ViewerApi> all = [] {
    std::vector<cli::ViewerApi> out;
    const cli::Units mm_deg{};
    const cli::Units m_rad{cli::LengthUnit::m, cli::AngleUnit::rad};
    for (const char* robot : {"rrp", "ur5"}) {
      for (const cli::Units& units : {mm_deg, m_rad}) {
        cli::RobotOptions options;
        options.robot = robot;
        out.emplace_back(cli::make_robot_setup(options, units), units);
      }
    }
    return out;
  }();
  return all;
}

/// "a=1&b=2" as query values (no percent-decoding: the server has done it).
cli::ApiQuery parse_query(std::string_view text) {
  cli::ApiQuery query;
  while (!text.empty()) {
    const size_t amp = text.find('&');
    const std::string_view item = text.substr(0, amp);
    const size_t eq = item.find('=');
    query[std::string(item.substr(0, eq))] =
        eq == std::string_view::npos ? std::string() : std::string(item.substr(eq + 1));
    if (amp == std::string_view::npos) break;
    text.remove_prefix(amp + 1);
  }
  return query;
}

/// No null where a computed number belongs: a null there stands for a NaN or an overflow.
void check_numbers(const json& value, const std::string& key) {
  if (value.is_object()) {
    for (const auto& item : value.items()) check_numbers(item.value(), item.key());
  } else if (value.is_array()) {
    for (const json& item : value) {
      if (key == "q" || key == "position" || key == "rotation" || key == "quaternion") {
        expect(!item.is_null(), fmt::format("a null in '{}'", key));
      }
      check_numbers(item, key);
    }
  }
}

void check_response(const cli::ApiResponse& response, std::string_view what) {
  const std::string where =
      fmt::format("{} -> {} {}", what, response.status, response.body.substr(0, 300));
  const int s = response.status;
  expect(s == 200 || s == 400 || s == 404 || s == 405 || s == 501,
         "an unexpected HTTP status: " + where);
  json body;
  try {
    body = json::parse(response.body);
  } catch (const json::exception& e) {
    expect(false, fmt::format("the body is not JSON ({}): {}", e.what(), where));
  }
  expect(body.is_object(), "the body is not an object: " + where);
  if (s != 200) {
    expect(body.contains("error") && body["error"].is_string() && !body["error"].empty() &&
               body.value("status", 0) == s,
           "an error body without its message and status: " + where);
    return;
  }
  check_numbers(body, "");
  if (body.contains("status") && body.contains("ok")) {  // an IK answer
    const std::string status = body["status"].get<std::string>();
    expect(body["ok"].get<bool>() == (status == "solved" || status == "singular"),
           "'ok' disagrees with 'status': " + where);
  }
}

}  // namespace

void fuzz_api(const std::uint8_t* data, std::size_t size) {
  FuzzInput in(data, size);
  const cli::ViewerApi& api = apis()[static_cast<size_t>(in.integer(0, 3))];
  const int kind = in.integer(0, 5);
  const std::string_view rest = in.rest();
  switch (kind) {
    case 0:
      check_response(api.model(), "model");
      break;
    case 1:
      check_response(api.fk(rest), "fk");
      break;
    case 2:
      check_response(api.ik(rest), "ik");
      break;
    case 3:
      check_response(api.workspace(parse_query(rest)), "workspace");
      break;
    case 5:
      check_response(api.plan_trajectory(rest), "plan_trajectory");
      break;
    default: {  // 4
      // "METHOD PATH?QUERY\nBODY"
      const size_t space = rest.find(' ');
      const size_t newline = rest.find('\n');
      const std::string_view method = rest.substr(0, std::min(space, newline));
      std::string_view target;
      if (space != std::string_view::npos && space < newline) {
        target = rest.substr(space + 1, newline == std::string_view::npos ? std::string_view::npos
                                                                          : newline - space - 1);
      }
      const std::string_view body =
          newline == std::string_view::npos ? std::string_view() : rest.substr(newline + 1);
      const size_t question = target.find('?');
      const std::string_view path = target.substr(0, question);
      const cli::ApiQuery query = question == std::string_view::npos
                                      ? cli::ApiQuery{}
                                      : parse_query(target.substr(question + 1));
      check_response(api.handle(method, path, body, query), "handle");
      break;
    }
  }
}

}  // namespace armkin::fuzz
