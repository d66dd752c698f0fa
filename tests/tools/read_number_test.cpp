// The one reading of numbers from option text (tools/recoat/read_number.hpp): the whole text is
// the number or it is refused, so "1.5x", "" and " 2" are errors the caller names.
#include "tools/recoat/read_number.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using recoat::cli::parse_integer;
using recoat::cli::parse_number;

TEST_CASE("a number is read only when the whole text is one", "[read_number]") {
  CHECK(parse_number("160") == 160.0);
  CHECK(parse_number("0.28") == 0.28);
  CHECK(parse_number("-2.5e-3") == -2.5e-3);
  CHECK(parse_number(".5") == 0.5);
  CHECK(std::isnan(parse_number("nan").value()));  // callers that need finite values refuse it
  for (const char* bad : {"", " 2", "2 ", "1.5x", "x", "1,5", "+1", "1e999"}) {
    INFO("text '" << bad << "'");
    CHECK_FALSE(parse_number(bad).has_value());
  }
}

TEST_CASE("an integer is read only when the whole text is one that fits", "[read_number]") {
  CHECK(parse_integer("60") == 60);
  CHECK(parse_integer("-3") == -3);
  CHECK(parse_integer("1767225600000000") == 1767225600000000LL);
  for (const char* bad : {"", "6.0", "1e3", "60 ", "99999999999999999999", "abc"}) {
    INFO("text '" << bad << "'");
    CHECK_FALSE(parse_integer(bad).has_value());
  }
}
