#pragma once
// A tiny JSON writer for summaries: null, booleans, numbers, strings, arrays and objects
// (keys keep their insertion order). Doubles are written in the shortest form that reads back
// to the same bits (fmt's "{}"), integers exactly; NaN and +-Inf, which JSON cannot hold, are
// written as null. Strings are escaped per RFC 8259 (quote, backslash, control characters).
//
//   io::Json summary = io::Json::object();
//   summary["particles"] = 25957;
//   summary["phi0_achieved"] = 0.8401;
//   summary["label"] = "C-12-50-0.84";
//   io::write_json_file(out / "summary.json", summary);
#include <blastgran/io/atomic_file.hpp>

#include <fmt/core.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

namespace blastgran::io {

class Json {
 public:
  using Array = std::vector<Json>;
  using Object = std::vector<std::pair<std::string, Json>>;

  Json() = default;  // null
  Json(std::nullptr_t) {}
  Json(bool value) : value_(value) {}
  Json(double value) : value_(value) {}
  Json(float value) : value_(double(value)) {}
  template <class I>
  requires(std::is_integral_v<I> && !std::is_same_v<I, bool>) Json(I value) {
    // Integers stay integers (a seed above 2^53 must not round through a double); unsigned
    // values above INT64_MAX keep their own alternative.
    if constexpr (std::is_unsigned_v<I>) {
      if (std::uint64_t(value) > std::uint64_t(INT64_MAX)) {
        value_ = std::uint64_t(value);
        return;
      }
    }
    value_ = static_cast<std::int64_t>(value);
  }
  Json(const char* value) : value_(std::string(value)) {}
  Json(std::string value) : value_(std::move(value)) {}
  Json(std::string_view value) : value_(std::string(value)) {}
  Json(Array values) : value_(std::move(values)) {}
  template <class T>
  Json(const std::vector<T>& values) : value_(Array(values.begin(), values.end())) {}

  static Json object() {
    Json j;
    j.value_ = Object{};
    return j;
  }
  static Json array(std::initializer_list<Json> values = {}) { return Json(Array(values)); }

  bool is_null() const { return std::holds_alternative<std::monostate>(value_); }
  bool is_object() const { return std::holds_alternative<Object>(value_); }

  /// Object member access; inserts a null member if absent. A null value becomes an object.
  Json& operator[](std::string_view key) {
    if (is_null()) value_ = Object{};
    require(is_object(), "json: member '{}' requested from a value that is not an object", key);
    auto& members = std::get<Object>(value_);
    for (auto& [name, value] : members)
      if (name == key) return value;
    members.emplace_back(std::string(key), Json());
    return members.back().second;
  }

  /// Appends a member to an object without looking for `key` among the members (a reader that
  /// has checked for duplicates itself; operator[] searches). A null value becomes an object.
  void append_member(std::string key, Json value) {
    if (is_null()) value_ = Object{};
    require(is_object(), "json: member '{}' appended to a value that is not an object", key);
    std::get<Object>(value_).emplace_back(std::move(key), std::move(value));
  }

  /// Appends to an array (a null value becomes an array).
  void push_back(Json value) {
    if (is_null()) value_ = Array{};
    require(std::holds_alternative<Array>(value_), "json: push_back on a value that is not an array");
    std::get<Array>(value_).push_back(std::move(value));
  }

  /// Serialises; `indent` > 0 pretty-prints with that many spaces per level.
  std::string dump(int indent = 2) const {
    std::string out;
    write(out, indent, 0);
    return out;
  }

  static void append_number(std::string& out, double value) {
    if (!std::isfinite(value)) {
      out += "null";
      return;
    }
    out += fmt::format("{}", value);  // shortest round-trip form, e.g. 0.1, 1e-06, 5e+300
  }

  static void append_string(std::string& out, std::string_view text) {
    out += '"';
    for (const char c : text) {
      switch (c) {
        case '"':
          out += "\\\"";
          break;
        case '\\':
          out += "\\\\";
          break;
        case '\b':
          out += "\\b";
          break;
        case '\f':
          out += "\\f";
          break;
        case '\n':
          out += "\\n";
          break;
        case '\r':
          out += "\\r";
          break;
        case '\t':
          out += "\\t";
          break;
        default:
          if (static_cast<unsigned char>(c) < 0x20)
            out += fmt::format("\\u{:04x}", static_cast<unsigned>(c));
          else
            out += c;  // UTF-8 bytes pass through unchanged
      }
    }
    out += '"';
  }

 private:
  void write(std::string& out, int indent, int level) const {
    const auto newline = [&](int depth) {
      if (indent <= 0) return;
      out += '\n';
      out.append(std::size_t(indent * depth), ' ');
    };
    if (is_null()) {
      out += "null";
    } else if (const bool* b = std::get_if<bool>(&value_)) {
      out += *b ? "true" : "false";
    } else if (const double* d = std::get_if<double>(&value_)) {
      append_number(out, *d);
    } else if (const std::int64_t* i = std::get_if<std::int64_t>(&value_)) {
      out += fmt::format("{}", *i);
    } else if (const std::uint64_t* u = std::get_if<std::uint64_t>(&value_)) {
      out += fmt::format("{}", *u);
    } else if (const std::string* s = std::get_if<std::string>(&value_)) {
      append_string(out, *s);
    } else if (const Array* a = std::get_if<Array>(&value_)) {
      out += '[';
      for (std::size_t k = 0; k < a->size(); ++k) {
        if (k) out += indent > 0 ? ", " : ",";
        (*a)[k].write(out, indent, level + 1);
      }
      out += ']';
    } else {
      const auto& members = std::get<Object>(value_);
      out += '{';
      for (std::size_t k = 0; k < members.size(); ++k) {
        if (k) out += ',';
        newline(level + 1);
        append_string(out, members[k].first);
        out += indent > 0 ? ": " : ":";
        members[k].second.write(out, indent, level + 1);
      }
      if (!members.empty()) newline(level);
      out += '}';
    }
  }

  std::variant<std::monostate, bool, double, std::int64_t, std::uint64_t, std::string, Array, Object> value_;
};

/// Writes `value` (pretty-printed, newline-terminated) to `path` atomically.
inline void write_json_file(const std::filesystem::path& path, const Json& value) {
  write_file_atomic(path, value.dump(2) + "\n");
}

}  // namespace blastgran::io
