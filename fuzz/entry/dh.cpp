// Fuzz target "dh": the DH text format (parse_dh_table) and its Model (make_dh_model).
#include "armkin/io/dh.hpp"

#include <fmt/format.h>

#include <string>

#include "../fuzz_input.hpp"
#include "../fuzz_targets.hpp"
#include "armkin/error.hpp"
#include "model_checks.hpp"

namespace armkin::fuzz {

void fuzz_dh(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  DhTable table;
  try {
    table = parse_dh_table(text, "fuzz.dh");
  } catch (const Error& e) {
    // Every parse error names the source and a line: "fuzz.dh:<line>: ...".
    const std::string_view message = e.what();
    expect(message.starts_with("fuzz.dh:") && message.size() > 8 && message[8] >= '1' &&
               message[8] <= '9',
           fmt::format("a DH parse error without file:line: '{}'", message));
    return;
  }
  expect(!table.rows.empty(), "a parsed DH table without rows");
  // The parser checks every value, so the table it returns must make a model, unless the
  // model's size passes kModelMaxReach_m (documented, checked by ModelBuilder::build).
  Model model;
  try {
    model = make_dh_model(table);
  } catch (const Error& e) {
    if (std::string_view(e.what()).find("the chain's size reaches") != std::string_view::npos)
      return;
    expect(false, fmt::format("a parsed DH table is refused by make_dh_model: {}", e.what()));
  }
  expect(model.dof() == static_cast<int>(table.rows.size()), "DH model dof != rows");
  check_model(model, size < 2048);
}

}  // namespace armkin::fuzz
