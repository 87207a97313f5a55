#pragma once
// Text for messages: input echoed back made safe to print, numbers of any size kept short.
#include <string>
#include <string_view>

namespace armkin {

/// `text` with every control character (terminal escapes included) and every byte that is not
/// UTF-8 written as \xNN (\n, \r, \t as such), so that echoing input cannot drive a terminal.
std::string printable(std::string_view text);

/// A number for a message: its shortest exact form below 1e9 in magnitude, 6 significant digits in
/// scientific notation from there (1e+308, never 309 digits); "inf", "-inf" and "nan" as such.
std::string message_number(double value);

}  // namespace armkin
