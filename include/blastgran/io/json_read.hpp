#pragma once
// Reading back the JSON files blastgran writes (summary.json, status.json, a sweep's sweep.json):
// the scalar members of the top-level object (null, booleans, numbers, strings), nested objects
// and arrays checked for syntax and skipped (at most max_json_depth deep); or, for a file to be
// rewritten with a few members changed (`blastgran analyze --update-summary`), the whole document
// as an io::Json that dumps back to the same text (integers stay integers). Numbers are read
// with from_chars, so the shortest round-trip form io::Json writes reads back to the same bits.
// Every error is an InputError naming the source and the byte offset; the text is bounded by the
// caller (read_json_scalars_file: io::read_regular_file with a size limit).
#include <blastgran/core/error.hpp>
#include <blastgran/io/json.hpp>
#include <blastgran/io/printable.hpp>
#include <blastgran/io/read_file.hpp>

#include <charconv>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_set>
#include <variant>

namespace blastgran::io {

/// Deepest nesting of objects and arrays accepted (a summary nests two levels).
inline constexpr int max_json_depth = 64;

/// A top-level scalar member: null (monostate), bool, number or string.
using JsonScalar = std::variant<std::monostate, bool, double, std::string>;

class JsonScalars {
 public:
  std::map<std::string, JsonScalar> members;

  bool has(const std::string& key) const { return members.count(key) != 0; }
  /// The number under `key`; nullopt when absent, null or not a number.
  std::optional<double> number(const std::string& key) const {
    const auto it = members.find(key);
    if (it == members.end()) return std::nullopt;
    if (const double* d = std::get_if<double>(&it->second)) return *d;
    return std::nullopt;
  }
  std::optional<bool> boolean(const std::string& key) const {
    const auto it = members.find(key);
    if (it == members.end()) return std::nullopt;
    if (const bool* b = std::get_if<bool>(&it->second)) return *b;
    return std::nullopt;
  }
  std::optional<std::string> string(const std::string& key) const {
    const auto it = members.find(key);
    if (it == members.end()) return std::nullopt;
    if (const std::string* s = std::get_if<std::string>(&it->second)) return *s;
    return std::nullopt;
  }
};

namespace detail {

class JsonScanner {
 public:
  JsonScanner(std::string_view text, std::string source) : text_(text), source_(std::move(source)) {}

  JsonScalars top_level() {
    JsonScalars out;
    skip_space();
    expect('{');
    skip_space();
    if (peek() == '}') {
      ++pos_;
    } else {
      for (;;) {
        skip_space();
        std::string key = string();
        skip_space();
        expect(':');
        skip_space();
        if (peek() == '{' || peek() == '[')
          (void)tree(1, /*keep=*/false);
        else
          out.members[std::move(key)] = scalar();
        skip_space();
        if (peek() == ',') {
          ++pos_;
          continue;
        }
        expect('}');
        break;
      }
    }
    skip_space();
    require(pos_ == text_.size(), "{}: unexpected text after the JSON object at byte {}", source_, pos_);
    return out;
  }

  /// The whole document (an object at the top), members in file order; a key twice in one object
  /// is an error (which of the two would a rewrite keep?).
  Json document() {
    skip_space();
    if (peek() != '{') bad("expected '{'");
    Json out = tree(0);
    skip_space();
    require(pos_ == text_.size(), "{}: unexpected text after the JSON object at byte {}", source_, pos_);
    return out;
  }

 private:
  /// The object or array at pos_ (nested `depth` levels inside the top object), or a scalar: a
  /// number without a fraction or an exponent that fits 64 bits stays an integer, so that the
  /// document dumps back unchanged. With `keep` false the value is only checked for syntax and
  /// nothing is built (the scalar reader skips nested values so: its memory stays flat, where a
  /// 16 MiB file of empty arrays would take hundreds of MB as a tree), and a key twice is allowed.
  Json tree(int depth, bool keep = true) {
    const char open = peek();
    if (open != '{' && open != '[') {
      if (!keep) {
        (void)scalar();
        return Json();
      }
      if (open == '-' || (open >= '0' && open <= '9')) return integer_or_number();
      const JsonScalar s = scalar();
      if (const bool* b = std::get_if<bool>(&s)) return Json(*b);
      if (const std::string* text = std::get_if<std::string>(&s)) return Json(*text);
      return Json();
    }
    if (depth > max_json_depth) bad("nested deeper than 64 levels");
    const char close = open == '{' ? '}' : ']';
    std::unordered_set<std::string> keys;
    Json out = open == '{' ? Json::object() : Json::array();
    ++pos_;
    skip_space();
    if (peek() == close) {
      ++pos_;
      return out;
    }
    for (;;) {
      skip_space();
      if (open == '{') {
        const std::size_t key_at = pos_;
        std::string key = string();
        if (keep && !keys.insert(key).second) {
          pos_ = key_at;
          bad("a key twice in one object");
        }
        skip_space();
        expect(':');
        skip_space();
        Json value = tree(depth + 1, keep);
        if (keep) out.append_member(std::move(key), std::move(value));
      } else {
        Json value = tree(depth + 1, keep);
        if (keep) out.push_back(std::move(value));
      }
      skip_space();
      if (peek() == ',') {
        ++pos_;
        continue;
      }
      if (peek() != close) bad(open == '{' ? "expected '}' or ','" : "expected ']' or ','");
      ++pos_;
      return out;
    }
  }

  Json integer_or_number() {
    const std::size_t start = pos_;
    const double value = number();
    const std::string_view token = text_.substr(start, pos_ - start);
    if (token.find_first_of(".eE") == std::string_view::npos) {
      std::int64_t i = 0;
      const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), i);
      // "-0" stays the double -0 (io::Json writes -0.0 so); every other integer stays integral.
      if (error == std::errc() && end == token.data() + token.size() && !(i == 0 && token[0] == '-'))
        return Json(i);
      std::uint64_t u = 0;
      const auto [uend, uerror] = std::from_chars(token.data(), token.data() + token.size(), u);
      if (uerror == std::errc() && uend == token.data() + token.size()) return Json(u);
    }
    return Json(value);
  }

  [[noreturn]] void bad(const char* what) const {
    fail("{}: malformed JSON at byte {}: {}", source_, pos_, what);
  }
  char peek() const { return pos_ < text_.size() ? text_[pos_] : '\0'; }
  void expect(char c) {
    if (peek() != c)
      bad(c == '}' ? "expected '}' or ','" : c == ':' ? "expected ':'" : "unexpected character");
    ++pos_;
  }
  void skip_space() {
    while (pos_ < text_.size() &&
           (text_[pos_] == ' ' || text_[pos_] == '\n' || text_[pos_] == '\r' || text_[pos_] == '\t'))
      ++pos_;
  }
  bool literal(std::string_view word) {
    if (text_.substr(pos_, word.size()) != word) return false;
    pos_ += word.size();
    return true;
  }

  static void append_utf8(std::string& out, std::uint32_t code) {
    if (code < 0x80) {
      out += char(code);
    } else if (code < 0x800) {
      out += char(0xC0 | (code >> 6));
      out += char(0x80 | (code & 0x3F));
    } else if (code < 0x10000) {
      out += char(0xE0 | (code >> 12));
      out += char(0x80 | ((code >> 6) & 0x3F));
      out += char(0x80 | (code & 0x3F));
    } else {
      out += char(0xF0 | (code >> 18));
      out += char(0x80 | ((code >> 12) & 0x3F));
      out += char(0x80 | ((code >> 6) & 0x3F));
      out += char(0x80 | (code & 0x3F));
    }
  }

  std::string string() {
    expect('"');
    std::string out;
    while (pos_ < text_.size()) {
      const char c = text_[pos_++];
      if (c == '"') return out;
      if (static_cast<unsigned char>(c) < 0x20) bad("control character in a string");
      if (c != '\\') {
        out += c;
        continue;
      }
      const char e = peek();
      ++pos_;
      switch (e) {
        case '"':
          out += '"';
          break;
        case '\\':
          out += '\\';
          break;
        case '/':
          out += '/';
          break;
        case 'b':
          out += '\b';
          break;
        case 'f':
          out += '\f';
          break;
        case 'n':
          out += '\n';
          break;
        case 'r':
          out += '\r';
          break;
        case 't':
          out += '\t';
          break;
        case 'u': {
          std::uint32_t code = 0;
          const auto digits = text_.substr(pos_, 4);
          const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), code, 16);
          if (digits.size() != 4 || error != std::errc() || end != digits.data() + 4) bad("bad \\u escape");
          pos_ += 4;
          if (code >= 0xDC00 && code <= 0xDFFF) bad("a \\u escape of a lone low surrogate");
          if (code >= 0xD800 && code <= 0xDBFF) {  // a high surrogate: its low half must follow
            std::uint32_t low = 0;
            const auto pair = text_.substr(pos_, 6);
            const auto [low_end, low_error] =
                pair.size() == 6 && pair.substr(0, 2) == "\\u"
                    ? std::from_chars(pair.data() + 2, pair.data() + 6, low, 16)
                    : std::from_chars_result{pair.data(), std::errc::invalid_argument};
            if (low_error != std::errc() || low_end != pair.data() + 6 || low < 0xDC00 || low > 0xDFFF)
              bad("a \\u escape of a lone high surrogate");
            pos_ += 6;
            code = 0x10000 + ((code - 0xD800) << 10) + (low - 0xDC00);
          }
          append_utf8(out, code);
          break;
        }
        default:
          bad("bad escape in a string");
      }
    }
    bad("unterminated string");
  }

  double number() {
    const std::size_t start = pos_;
    while (pos_ < text_.size() &&
           (std::string_view("+-0123456789.eE").find(text_[pos_]) != std::string_view::npos))
      ++pos_;
    double value = 0.0;
    const char* first = text_.data() + start;
    const char* last = text_.data() + pos_;
    const auto [end, error] = std::from_chars(first, last, value);
    if (pos_ == start || error != std::errc() || end != last) bad("bad number");
    return value;
  }

  JsonScalar scalar() {
    const char c = peek();
    if (c == '"') return string();
    if (literal("null")) return std::monostate{};
    if (literal("true")) return true;
    if (literal("false")) return false;
    if (c == '-' || (c >= '0' && c <= '9')) return number();
    bad("expected a value");
  }

  std::string_view text_;
  std::string source_;
  std::size_t pos_ = 0;
};

}  // namespace detail

/// The top-level scalar members of a JSON object; InputError naming `source` if malformed.
inline JsonScalars parse_json_scalars(std::string_view text, const std::string& source) {
  return detail::JsonScanner(text, source).top_level();
}

/// Largest JSON file read back [bytes]: a summary is a few kB.
inline constexpr std::uint64_t max_json_bytes = 16 * mib;

/// Reads `path` (a regular file of at most max_json_bytes) and parses its scalar members.
inline JsonScalars read_json_scalars_file(const std::filesystem::path& path, const std::string& what) {
  return parse_json_scalars(read_regular_file(path, max_json_bytes, what), path.string());
}

/// The whole JSON object `text` as an io::Json; InputError naming `source` if malformed.
inline Json parse_json_document(std::string_view text, const std::string& source) {
  return detail::JsonScanner(text, source).document();
}

/// Largest JSON file read back whole [bytes]: a summary is a few kB, and a tree takes tens of
/// bytes a value.
inline constexpr std::uint64_t max_json_document_bytes = 1 * mib;

/// Reads `path` (a regular file of at most max_json_document_bytes) as a whole JSON object.
inline Json read_json_document_file(const std::filesystem::path& path, const std::string& what) {
  return parse_json_document(read_regular_file(path, max_json_document_bytes, what), path.string());
}

}  // namespace blastgran::io
