// The CSR contact list shared by the engine's grain, image and wall lists
// (dem/contact_list.hpp): rows, range checks against a damaged checkpoint, slack trimming,
// and the checkpoint order (start, partner, history) that the run format relies on.
#include <blastgran/dem/contact_list.hpp>

#include <catch2/catch.hpp>

#include <string>

using namespace blastgran;
using namespace blastgran::dem;

namespace {

/// Records what a save() writes, in order.
struct Recorder {
  std::vector<std::string> written;
  template <class T>
  void vector(const std::vector<T>& v) {
    written.push_back(std::to_string(v.size()) + "x" + std::to_string(sizeof(T)));
  }
};

ContactList<2> three_rows() {
  ContactList<2> list;
  list.reset(3);
  list.partner.push_back(2);  // row 0: partners 2 and 1
  list.history.push_back(StoredHistory<2>(1e-6f, 0.0f));
  list.partner.push_back(1);
  list.history.push_back(StoredHistory<2>::Zero());
  list.close_row(0);
  list.close_row(1);          // row 1: empty
  list.partner.push_back(0);  // row 2: partner 0
  list.history.push_back(StoredHistory<2>(0.0f, 2e-6f));
  list.close_row(2);
  return list;
}

}  // namespace

TEST_CASE("contact list: rows in CSR form", "[dem][contact_list]") {
  const auto list = three_rows();
  CHECK(list.rows() == 3);
  CHECK(list.size() == 3);
  CHECK(list.start == std::vector<std::uint32_t>{0, 2, 2, 3});
  CHECK(list.begin(0) == 0);
  CHECK(list.end(0) == 2);
  CHECK(list.begin(1) == list.end(1));
  CHECK(list.partner[list.begin(2)] == 0);
  CHECK(list.history[list.begin(2)] == StoredHistory<2>(0.0f, 2e-6f));
  // A rebuild starts from empty rows.
  auto rebuilt = list;
  rebuilt.reset(2);
  CHECK(rebuilt.rows() == 2);
  CHECK(rebuilt.size() == 0);
  CHECK(rebuilt.history.empty());
  CHECK(rebuilt.start == std::vector<std::uint32_t>{0, 0, 0});
}

TEST_CASE("contact list: range checks reject a damaged list", "[dem][contact_list]") {
  const auto list = three_rows();
  CHECK(list.valid(3, 3));
  CHECK_FALSE(list.valid(4, 3));  // another grain count
  CHECK_FALSE(list.valid(3, 2));  // partner 2 beyond 2 partners
  auto unsorted = list;
  unsorted.start = {0, 3, 2, 3};
  CHECK_FALSE(unsorted.valid(3, 3));
  auto short_history = list;
  short_history.history.pop_back();
  CHECK_FALSE(short_history.valid(3, 3));
  auto short_rows = list;
  short_rows.start.back() = 2;  // the last row ends before the entries do
  CHECK_FALSE(short_rows.valid(3, 3));
}

TEST_CASE("contact list: trim gives back slack above 3 %", "[dem][contact_list]") {
  ContactList<3> list;
  list.reset(1);
  list.partner.reserve(10000);
  list.history.reserve(10000);
  for (std::uint32_t k = 0; k < 1000; ++k) {
    list.partner.push_back(k);
    list.history.push_back(StoredHistory<3>::Zero());
  }
  list.close_row(0);
  list.trim();
  CHECK(list.partner.capacity() <= 1000 + 31 + 64);
  CHECK(list.history.capacity() <= 1000 + 31 + 64);
  CHECK(list.size() == 1000);
  // Slack within the allowance is kept (no reallocation on every rebuild).
  list.partner.reserve(1090);
  const auto kept = list.partner.capacity();
  list.trim();
  CHECK(list.partner.capacity() == kept);
}

TEST_CASE("contact list: a checkpoint holds start, partner, history in that order", "[dem][contact_list]") {
  Recorder out;
  three_rows().save(out);
  // The history is kept in single precision: 8 bytes an entry in 2D.
  CHECK(out.written ==
        std::vector<std::string>{"4x4", "3x4", "3x" + std::to_string(sizeof(StoredHistory<2>))});
  CHECK(sizeof(StoredHistory<2>) == 8);
}
