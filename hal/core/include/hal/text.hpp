#pragma once
// Reading numbers a user typed and showing text a user gave, for every program's inputs (the
// firmware's configuration files, the simulator's scenario files and options, link specs):
// one definition. Start-up code: it returns std::string.
#include <cstddef>
#include <string>
#include <string_view>

namespace usv::hal {

// One finite number, the whole text ("1e-3", "+2", "-0.5"; not " 1", "0x10", "nan", "1e999"):
// std::from_chars, no locale, never an exception.
bool parse_number(std::string_view text, double& out);
// One whole number in decimal, the whole text, that fits a long.
bool parse_integer(std::string_view text, long& out);
// `text` fit for one line of a terminal: bytes outside printable ASCII as \xNN, and cut after
// `max_bytes` bytes with "..." (0: never cut).
std::string printable(std::string_view text, std::size_t max_bytes);

}  // namespace usv::hal
