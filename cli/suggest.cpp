#include "suggest.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>

namespace armkin::cli {

namespace {

std::vector<std::string> command_names(const std::vector<Subcommand>& commands) {
  std::vector<std::string> names;
  for (const Subcommand& c : commands) names.push_back(c.app->get_name());
  return names;
}

/// Index of the first argument that names a subcommand; args.size() when none does.
size_t subcommand_position(const std::vector<std::string>& args,
                           const std::vector<Subcommand>& commands) {
  const std::vector<std::string> names = command_names(commands);
  for (size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--") break;
    if (std::find(names.begin(), names.end(), args[i]) != names.end()) return i;
  }
  return args.size();
}

}  // namespace

int edit_distance(std::string_view a, std::string_view b) {
  // Optimal string alignment distance, three rows.
  const size_t n = b.size();
  std::vector<int> before(n + 1), previous(n + 1), current(n + 1);
  for (size_t j = 0; j <= n; ++j) previous[j] = static_cast<int>(j);
  for (size_t i = 1; i <= a.size(); ++i) {
    current[0] = static_cast<int>(i);
    for (size_t j = 1; j <= n; ++j) {
      const int cost = a[i - 1] == b[j - 1] ? 0 : 1;
      current[j] = std::min({previous[j] + 1, current[j - 1] + 1, previous[j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
        current[j] = std::min(current[j], before[j - 2] + 1);
      }
    }
    std::swap(before, previous);
    std::swap(previous, current);
  }
  return previous[n];
}

std::optional<std::string> nearest_name(std::string_view name,
                                        const std::vector<std::string>& candidates) {
  std::optional<std::string> best;
  int best_distance = 0;
  for (const std::string& candidate : candidates) {
    const int d = edit_distance(name, candidate);
    if (!best || d < best_distance) {
      best = candidate;
      best_distance = d;
    }
  }
  if (!best || best_distance > 2 || best_distance >= static_cast<int>(name.size())) return {};
  return best;
}

std::vector<std::string> subcommand_first(const std::vector<std::string>& args,
                                          const std::vector<Subcommand>& commands) {
  const size_t at = subcommand_position(args, commands);
  if (at == 0 || at == args.size()) return args;
  std::vector<std::string> out;
  out.push_back(args[at]);
  out.insert(out.end(), args.begin(), args.begin() + static_cast<std::ptrdiff_t>(at));
  out.insert(out.end(), args.begin() + static_cast<std::ptrdiff_t>(at) + 1, args.end());
  return out;
}

std::optional<std::string> unknown_command_message(const std::vector<std::string>& args,
                                                   const std::vector<Subcommand>& commands) {
  if (args.empty() || args.front().starts_with("-")) return {};
  if (subcommand_position(args, commands) != args.size()) return {};
  const std::vector<std::string> names = command_names(commands);
  const std::string& word = args.front();
  const std::optional<std::string> near = nearest_name(word, names);
  return fmt::format("unknown command '{}': {}expected one of {} (`armkin --help` says more)", word,
                     near ? fmt::format("did you mean '{}'? ", *near) : "", fmt::join(names, ", "));
}

std::optional<std::string> unknown_option_message(const std::vector<std::string>& args,
                                                  const std::vector<Subcommand>& commands) {
  const size_t at = subcommand_position(args, commands);
  if (at == args.size()) return {};
  const CLI::App* app = nullptr;
  for (const Subcommand& c : commands) {
    if (c.app->get_name() == args[at]) app = c.app;
  }
  std::vector<std::string> known;
  for (const CLI::Option* option : app->get_options()) {
    for (const std::string& name : option->get_lnames()) known.push_back("--" + name);
  }
  for (size_t i = at + 1; i < args.size(); ++i) {
    if (args[i] == "--") break;
    if (!args[i].starts_with("--")) continue;
    const std::string name = args[i].substr(0, args[i].find('='));
    if (std::find(known.begin(), known.end(), name) != known.end()) continue;
    const std::optional<std::string> near = nearest_name(name, known);
    return fmt::format("{}: unknown option '{}'{} (`armkin {} --help` lists the options)",
                       app->get_name(), name,
                       near ? fmt::format(": did you mean '{}'?", *near) : "", app->get_name());
  }
  return {};
}

}  // namespace armkin::cli
