// Reading a number from command-line text: the whole text must be the number (no trailing
// characters, no leading spaces), so that "1.5x" or "" is an error the caller names, not 1.5 or 0.
// One reading for every option that takes numbers as text (--segments, --window, --vary,
// --ratios, demo-printer's options), so they accept and refuse the same spellings.
#pragma once

#include <optional>
#include <string>

namespace recoat::cli {

// A decimal floating-point number (std::from_chars: "1e-3", "-2", ".5"; no "+", no hex); also
// "inf" and "nan", which callers that need a finite value refuse themselves.
std::optional<double> parse_number(const std::string& text);

// A decimal integer that fits a long long.
std::optional<long long> parse_integer(const std::string& text);

}  // namespace recoat::cli
