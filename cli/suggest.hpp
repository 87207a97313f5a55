#pragma once
// The command line's own checks before and after CLI11 parses it: options given before the
// subcommand (`armkin --length m fk ...`) moved after it, and unknown subcommands and options
// answered with the nearest known name.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "commands.hpp"

namespace armkin::cli {

/// Edit distance (insertions, deletions, substitutions, adjacent swaps) between two names.
int edit_distance(std::string_view a, std::string_view b);

/// The candidate nearest to `name` when it is near enough to be a typo of it (at most 2 edits,
/// and fewer than its length), else nothing.
std::optional<std::string> nearest_name(std::string_view name,
                                        const std::vector<std::string>& candidates);

/// The arguments (without the program name) with every option before the first subcommand
/// moved after it, so that `--length m fk 1 2 3` reads as `fk --length m 1 2 3`.
std::vector<std::string> subcommand_first(const std::vector<std::string>& args,
                                          const std::vector<Subcommand>& commands);

/// "unknown command 'fx': did you mean 'fk'? ..." when the first argument is neither an option
/// nor a subcommand; nothing otherwise.
std::optional<std::string> unknown_command_message(const std::vector<std::string>& args,
                                                   const std::vector<Subcommand>& commands);

/// "fk: unknown option '--tpi': did you mean '--tip'? ..." for the first --option after the
/// subcommand that it does not have; nothing when every option is known.
std::optional<std::string> unknown_option_message(const std::vector<std::string>& args,
                                                  const std::vector<Subcommand>& commands);

}  // namespace armkin::cli
