// System labels (model/label.hpp): parsing, strict rejection, canonical formatting.
#include <blastgran/model/label.hpp>

#include <catch2/catch.hpp>

#include <string>

using blastgran::InputError;
using blastgran::model::format_label;
using blastgran::model::parse_label;

TEST_CASE("labels of the paper parse into geometry, radii in metres and phi0", "[label]") {
  const auto ring = parse_label("C-12-50-0.84");
  CHECK(ring.dimension == 2);
  CHECK(ring.R_in_m == Approx(0.012).epsilon(1e-15));
  CHECK(ring.R_out_m == Approx(0.050).epsilon(1e-15));
  CHECK(ring.phi0 == 0.84);
  CHECK(ring.thickness_m() == Approx(0.038).epsilon(1e-14));

  const auto shell = parse_label("S-12-60-0.68");
  CHECK(shell.dimension == 3);
  CHECK(shell.R_out_m == Approx(0.060).epsilon(1e-15));
  CHECK(shell.phi0 == 0.68);

  const auto fractional = parse_label("C-12.5-50.25-0.6");
  CHECK(fractional.R_in_m == Approx(0.0125).epsilon(1e-15));
  CHECK(fractional.R_out_m == Approx(0.05025).epsilon(1e-15));
}

TEST_CASE("format_label is the canonical inverse of parse_label", "[label]") {
  for (const char* text :
       {"C-12-50-0.84", "S-12-60-0.68", "C-120-240-0.84", "C-12-50-0.4", "C-12.5-50-0.6"}) {
    const auto parsed = parse_label(text);
    CHECK(format_label(parsed) == text);
    CHECK(parse_label(format_label(parsed)) == parsed);
  }
  // Non-canonical spellings parse to the same system and format canonically.
  CHECK(format_label(parse_label("C-12-50-0.60")) == "C-12-50-0.6");
  CHECK(format_label(parse_label("C-012-50.0-0.840")) == "C-12-50-0.84");
}

TEST_CASE("malformed labels throw one-line InputErrors naming the label and the rule", "[label]") {
  struct Case {
    const char* label;
    const char* fragment;  // part of the message that names the broken rule
  };
  const Case cases[] = {
      {"C-12-50", "expected 4 fields"},
      {"C-12-50-0.84-1", "expected 4 fields"},
      {"", "expected 4 fields"},
      {"X-12-50-0.8", "must be C (2D cylinder) or S (3D sphere)"},
      {"c-12-50-0.8", "must be C (2D cylinder) or S (3D sphere)"},
      {"C-twelve-50-0.8", "not a plain decimal"},
      {"C-12-50-0.84x", "not a plain decimal"},
      {"C-12-50-0.84 ", "not a plain decimal"},
      {" C-12-50-0.84", "must be C"},
      {"C-12-5e1-0.84", "not a plain decimal"},
      {"C-12-inf-0.84", "not a plain decimal"},
      {"C-12-50-", "not a plain decimal"},
      {"C-12-50-.", "not a plain decimal"},
      {"C-1.2.3-50-0.8", "not a plain decimal"},
      {"C--12-50-0.8", "expected 4 fields"},
      {"C-0-50-0.84", "inner radius 0 mm must be > 0"},
      {"C-50-50-0.84", "must exceed the inner radius"},
      {"C-50-12-0.84", "must exceed the inner radius"},
      {"C-12-50-0", "must lie in (0, 1)"},
      {"C-12-50-1", "must lie in (0, 1)"},
      {"C-12-50-1.5", "must lie in (0, 1)"},
  };
  for (const auto& c : cases) {
    INFO("label \"" << c.label << "\"");
    try {
      parse_label(c.label);
      FAIL("no exception");
    } catch (const InputError& error) {
      const std::string message = error.what();
      CHECK(message.find(c.fragment) != std::string::npos);
      CHECK(message.find(std::string("\"") + c.label + "\"") != std::string::npos);
      CHECK(message.find('\n') == std::string::npos);
    }
  }
}
