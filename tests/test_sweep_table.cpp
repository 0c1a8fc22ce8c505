// The sweep's tables (study/sweep_table.hpp) against hand-computed numbers, and the JSON reader
// that reads the runs' summaries back (io/json_read.hpp).
#include <blastgran/core/error.hpp>
#include <blastgran/io/json.hpp>
#include <blastgran/io/json_read.hpp>
#include <blastgran/model/system_model.hpp>
#include <blastgran/study/sweep_table.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

using namespace blastgran;
using study::RunRecord;

namespace {

RunRecord run(std::uint64_t seed, std::map<std::string, std::optional<double>> values, bool bw_ended = false,
              bool rw_ended = false, const std::string& status = "complete",
              const std::string& label = "C-12-50-0.84") {
  RunRecord r;
  r.label = label;
  r.seed = seed;
  r.status = status;
  r.values = std::move(values);
  r.BW_record_ended = bw_ended;
  r.RW_record_ended = rw_ended;
  return r;
}

// Three completed runs, a failed one and another system's: the numbers of the comments below.
std::vector<RunRecord> example() {
  return {run(1, {{"V_BW", 0.5},
                  {"t_DW_in", 0.5},
                  {"t_BW_out", 2.5},
                  {"V_RW", 0.4},
                  {"t_SSW_in", 5.0},
                  {"V_TEW_t", 0.8},
                  {"t_REW_h_in", 1.0},
                  {"r_in_REW_h", 0.1},
                  {"V_mean_over_V_G_phi", 0.8}}),
          // the RW had not come back when the record ended
          run(2,
              {{"V_BW", 0.6},
               {"t_DW_in", 0.7},
               {"t_BW_out", 2.4},
               {"V_TEW_t", 1.0},
               {"t_REW_h_in", 1.2},
               {"r_in_REW_h", 0.12},
               {"V_mean_over_V_G_phi", 0.9}},
              false, true),
          // the RW died; no TEW_t found
          run(3, {{"V_BW", 0.4}, {"t_DW_in", 0.6}, {"t_BW_out", 3.0}, {"V_mean_over_V_G_phi", 1.0}}),
          run(4, {{"V_BW", 9.0}}, false, false, "failed"),
          run(1, {{"V_BW", 7.0}}, false, false, "complete", "C-48-150-0.84")};
}

}  // namespace

TEST_CASE("sweep table: mean, sample sd, found / record ended / absent", "[sweep]") {
  const auto row = study::aggregate("C-12-50-0.84", example());
  CHECK(row.n_runs == 3);
  CHECK(row.n_incomplete == 1);
  const auto& bw = row.quantities.at("V_BW");
  CHECK(bw.spread.found == 3);
  CHECK(*bw.spread.mean == Approx(0.5));
  CHECK(*bw.spread.sd == Approx(0.1));  // sqrt((0.01 + 0 + 0.01) / 2)
  CHECK(bw.record_ended == 0);
  CHECK(bw.absent == 0);
  for (const char* q : {"V_RW", "t_SSW_in"}) {
    const auto& s = row.quantities.at(q);
    CHECK(s.spread.found == 1);
    CHECK(s.record_ended == 1);
    CHECK(s.absent == 1);
    CHECK(!s.spread.sd);  // one value: no sample sd
  }
  CHECK(*row.quantities.at("V_RW").spread.mean == Approx(0.4));
  const auto& tew = row.quantities.at("V_TEW_t");
  CHECK(tew.spread.found == 2);
  CHECK(*tew.spread.mean == Approx(0.9));
  CHECK(*tew.spread.sd == Approx(std::sqrt(0.02)));
  CHECK(tew.record_ended == 0);  // run 2 has it; run 3's RW died: absent, not record ended
  CHECK(tew.absent == 1);
  const auto& rcr = row.quantities.at("r_cr");
  CHECK(rcr.spread.found == 0);
  CHECK(rcr.record_ended == 1);
  CHECK(rcr.absent == 2);
  CHECK(!rcr.spread.mean);
  for (const auto& [name, s] : row.quantities)
    CHECK(s.spread.found + s.record_ended + s.absent == row.n_runs);
  CHECK(*row.V_mean_over_V_G_phi.mean == Approx(0.9));
  CHECK(*row.V_mean_over_V_G_phi.sd == Approx(0.1));
}

TEST_CASE("sweep table: a BW record end makes every later wave record-ended", "[sweep]") {
  const std::vector<RunRecord> runs = {run(1, {{"t_DW_in", 0.5}}, true, true),
                                       run(2, {{"t_DW_in", 0.6}}, true, false)};
  const auto row = study::aggregate("C-12-50-0.84", runs);
  CHECK(row.quantities.at("t_DW_in").spread.found == 2);
  for (const char* q : {"V_BW", "t_BW_out", "V_RW", "t_SSW_in", "V_TEW_t", "t_REW_h_in", "r_cr"}) {
    CHECK(row.quantities.at(q).record_ended == 2);
    CHECK(row.quantities.at(q).absent == 0);
  }
}

TEST_CASE("sweep table: threshold radii and durations from the mean velocities", "[sweep]") {
  const auto row = study::aggregate("C-12-50-0.84", example());
  // Means: t~_DW,in 0.6, t~_REWh,in 1.1, r~_in,REWh 0.11, V~_BW 0.5, V~_TEW_t 0.9, V~_RW 0.4.
  const auto system = model::parse_label("C-12-50-0.84");
  const double tau = model::system_numbers(system).tau_s, h = system.thickness_m(), v = h / tau;
  const double R_in = system.R_in_m, R_REWh = R_in + 0.11 * h;
  // R^I: the RW meets the inner surface when the REW_h does (Eq. 7, in SI).
  REQUIRE(row.R_out_th_I_m);
  const double R1 = *row.R_out_th_I_m;
  CHECK((R1 - R_in) / (0.5 * v) + (R1 - R_REWh) / (0.4 * v) == Approx((1.1 - 0.6) * tau));
  // R^II: the TEW_t catches the BW there.
  REQUIRE(row.R_out_th_II_m);
  const double R2 = *row.R_out_th_II_m;
  CHECK(0.6 * tau + (R2 - R_in) / (0.5 * v) == Approx(1.1 * tau + (R2 - R_REWh) / (0.9 * v)));
  // r~_cr = (1.1 - 0.6 - 0.11/0.9) / (1/0.5 - 1/0.9) = 0.425 < 0.5: Dt~_I = 0 and
  // Dt~_II = t~_RW(0.5) - t~_BW(0.5) = (2.6 + 0.5/0.4) - (0.6 + 0.5/0.5) = 2.25; no Dt~_III.
  REQUIRE(row.Dt_I);
  CHECK(*row.Dt_I == Approx(0.0).margin(1e-12));
  REQUIRE(row.Dt_II);
  CHECK(*row.Dt_II == Approx(2.25));
  CHECK(!row.Dt_III);
  // Without a V~_RW (every RW died) neither R^I nor the durations exist.
  const auto died = study::aggregate("C-12-50-0.84", {example()[2]});
  CHECK(!died.R_out_th_I_m);
  CHECK(!died.Dt_II);
}

TEST_CASE("sweep table: CSV layout", "[sweep]") {
  const auto runs = example();
  const std::string table = study::table_csv({study::aggregate("C-12-50-0.84", runs)});
  const std::string header = table.substr(0, table.find('\n'));
  CHECK(header.rfind("label,n_runs,n_incomplete,V_BW_mean,V_BW_sd,V_BW_found,V_BW_record_ended,V_BW_absent,",
                     0) == 0);
  CHECK(header.find(",R_out_th_I_m,R_out_th_II_m,Dt_I,Dt_II,Dt_III,V_mean_over_V_G_phi_mean,"
                    "V_mean_over_V_G_phi_sd,r_cr_profile_mean,r_cr_profile_sd,r_cr_profile_found,"
                    "r_cr_profile_judged") != std::string::npos);
  CHECK(table.find("\nC-12-50-0.84,3,1,0.5,0.1,3,0,0,") != std::string::npos);
  const std::string rows = study::runs_csv(runs);
  CHECK(rows.rfind(
            "label,seed,dimension,domain,t_end_over_tau,status,wall_s,particle_steps_per_s,steps,particles,"
            "V_BW,V_TEW_t,V_RW,t_DW_in,t_REW_h_in,t_BW_out,t_SSW_in,r_cr,r_in_REW_h,",
            0) == 0);
  CHECK(std::count(rows.begin(), rows.end(), '\n') == 6);
  CHECK(study::cell(std::optional<double>(1.0 / 3.0)) == "0.333333333");
  CHECK(study::cell(std::optional<double>(INFINITY)) == "inf");
  CHECK(study::cell(std::optional<double>()).empty());
}

TEST_CASE("json reader: the scalar members of what io::Json writes", "[sweep][json]") {
  auto j = io::Json::object();
  j["label"] = "C-12-50-0.84";
  j["seed"] = 18446744073709551615ull;
  j["V_BW"] = 0.1 + 0.2;  // not a short decimal: must read back bit for bit
  j["V_RW"] = io::Json();
  j["converged"] = true;
  j["quote"] = "a \"b\"\n\\ \u00e9";
  j["inputs"]["nested"] = io::Json::array({1, io::Json::object(), "x"});
  const auto s = io::parse_json_scalars(j.dump(), "test");
  CHECK(s.string("label") == "C-12-50-0.84");
  CHECK(s.number("V_BW") == 0.1 + 0.2);
  CHECK(!s.number("V_RW"));
  CHECK(s.has("V_RW"));
  CHECK(s.boolean("converged") == true);
  CHECK(s.string("quote") == "a \"b\"\n\\ \u00e9");
  CHECK(!s.has("inputs"));  // nested values are skipped
  CHECK(s.number("seed") == Approx(1.8446744073709552e19));
  for (const char* bad : {"", "{", "{\"a\": }", "{\"a\": 1,}", "{\"a\": [1, 2}", "{\"a\": 1} x",
                          "{\"a\": \"x}", "{\"a\": 1e999}", "{\"a\": tru}", "[1]"})
    CHECK_THROWS_AS(io::parse_json_scalars(bad, "bad"), InputError);
  const std::string deep = "{\"a\": " + std::string(100, '[') + std::string(100, ']') + "}";
  CHECK_THROWS_WITH(io::parse_json_scalars(deep, "deep"), Catch::Contains("nested deeper than 64"));
}

TEST_CASE("json reader: a whole document reads back to the same text", "[sweep][json]") {
  // What `analyze --update-summary` relies on: a summary read as a document and written again is
  // byte for byte what io::Json wrote (members in order, integers integral, -0 and doubles exact).
  auto j = io::Json::object();
  j["label"] = "C-12-50-0.84";
  j["seed"] = 18446744073709551615ull;
  j["steps"] = -42;
  j["youngs_modulus_Pa"] = 78e9;  // an integral double: written as an integer, read as one
  j["V_BW"] = 0.1 + 0.2;
  j["tiny"] = 1e-300;
  j["minus_zero"] = -0.0;
  j["V_RW"] = io::Json();
  j["converged"] = false;
  j["quote"] = "a \"b\"\n\\ \u00e9";
  j["inputs"]["nested"] = io::Json::array({1, io::Json::object(), "x", io::Json::array()});
  j["inputs"]["empty"] = io::Json::object();
  const std::string text = j.dump();
  const auto back = io::parse_json_document(text, "test");
  CHECK(back.dump() == text);
  CHECK(io::parse_json_document(j.dump(0), "compact").dump() == text);
  auto changed = back;
  changed["V_BW"] = 0.5;  // replaced in place, not appended
  CHECK(changed.dump().find("\"V_BW\": 0.5,\n  \"tiny\"") != std::string::npos);
  for (const char* bad : {"", "{", "{\"a\": }", "{\"a\": 1,}", "{\"a\": [1, 2}", "{\"a\": 1} x",
                          "{\"a\": \"x}", "{\"a\": 1e999}", "{\"a\": tru}", "[1]", "1",
                          "{\"a\": \"\\ud83d\"}", "{\"a\": \"\\ude00\"}", "{\"a\": \"\\ud83d\\u0041\"}"})
    CHECK_THROWS_AS(io::parse_json_document(bad, "bad"), InputError);
  // A key twice: refused (a rewrite would keep one of them silently); the scalar reader keeps the last.
  CHECK_THROWS_WITH(io::parse_json_document("{\"a\": 1, \"b\": {\"c\": 1, \"c\": 2}}", "dup"),
                    Catch::Contains("a key twice"));
  // Escapes: a surrogate pair is one 4-byte UTF-8 character, written back as its bytes.
  const auto escaped = io::parse_json_document("{\"s\": \"\\u00e9\\ud83d\\ude00\\n\\/\"}", "escapes");
  CHECK(escaped.dump(0) == "{\"s\":\"\u00e9\xf0\x9f\x98\x80\\n/\"}");
  // Nesting: 64 levels below the top object read by both readers, 65 by neither.
  const auto nest = [](int levels) {
    return "{\"a\": " + std::string(std::size_t(levels), '[') + std::string(std::size_t(levels), ']') + "}";
  };
  CHECK_NOTHROW(io::parse_json_document(nest(64), "64"));
  CHECK_NOTHROW(io::parse_json_scalars(nest(64), "64"));
  CHECK_THROWS_WITH(io::parse_json_document(nest(65), "65"), Catch::Contains("nested deeper than 64"));
  CHECK_THROWS_WITH(io::parse_json_scalars(nest(65), "65"), Catch::Contains("nested deeper than 64"));
}
