#include "core/common/json.hpp"

#include <sys/stat.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "core/common/error.hpp"

namespace aerial {
namespace {

class Parser {
 public:
  Parser(const std::string& text, const std::string& origin) : s_(text), origin_(origin) {}

  JsonValue document() {
    skip_space();
    JsonValue v = value(0);
    skip_space();
    if (pos_ != s_.size()) error("text after the JSON value");
    return v;
  }

 private:
  [[noreturn]] void error(const std::string& what) const {
    fail(ErrorKind::Parse, origin_, ":", line_, ": ", what);
  }

  void skip_space() {
    while (pos_ < s_.size()) {
      const char c = s_[pos_];
      if (c == '\n') ++line_;
      if (c != ' ' && c != '\t' && c != '\n' && c != '\r') break;
      ++pos_;
    }
  }

  bool literal(const char* word) {
    const std::size_t n = std::char_traits<char>::length(word);
    if (s_.compare(pos_, n, word) != 0) return false;
    pos_ += n;
    return true;
  }

  JsonValue value(int depth) {
    if (pos_ >= s_.size()) error("unexpected end of the text");
    JsonValue v;
    v.line = line_;
    const char c = s_[pos_];
    if (c == '{' || c == '[') {
      if (depth >= kJsonMaxDepth)
        error("nested deeper than " + std::to_string(kJsonMaxDepth) + " levels");
      if (c == '{')
        object(&v, depth + 1);
      else
        array(&v, depth + 1);
    } else if (c == '"') {
      v.kind = JsonValue::Kind::String;
      v.string = string();
    } else if (c == 't' && literal("true")) {
      v.kind = JsonValue::Kind::Bool;
      v.boolean = true;
    } else if (c == 'f' && literal("false")) {
      v.kind = JsonValue::Kind::Bool;
    } else if (c == 'n' && literal("null")) {
      v.kind = JsonValue::Kind::Null;
    } else if (c == '-' || (c >= '0' && c <= '9')) {
      v.kind = JsonValue::Kind::Number;
      v.number = number();
    } else {
      error(std::string("unexpected character '") + c + "'");
    }
    return v;
  }

  void object(JsonValue* v, int depth) {
    v->kind = JsonValue::Kind::Object;
    ++pos_;  // {
    skip_space();
    if (pos_ < s_.size() && s_[pos_] == '}') {
      ++pos_;
      return;
    }
    for (;;) {
      skip_space();
      if (pos_ >= s_.size() || s_[pos_] != '"') error("expected a key in quotes");
      std::string key = string();
      for (const auto& m : v->members)
        if (m.first == key) error("key \"" + key + "\" given twice");
      skip_space();
      if (pos_ >= s_.size() || s_[pos_] != ':') error("expected ':' after \"" + key + "\"");
      ++pos_;
      skip_space();
      JsonValue item = value(depth);
      v->members.emplace_back(std::move(key), std::move(item));
      skip_space();
      if (pos_ < s_.size() && s_[pos_] == ',') {
        ++pos_;
        continue;
      }
      if (pos_ < s_.size() && s_[pos_] == '}') {
        ++pos_;
        return;
      }
      error("expected ',' or '}' in an object");
    }
  }

  void array(JsonValue* v, int depth) {
    v->kind = JsonValue::Kind::Array;
    ++pos_;  // [
    skip_space();
    if (pos_ < s_.size() && s_[pos_] == ']') {
      ++pos_;
      return;
    }
    for (;;) {
      skip_space();
      v->items.push_back(value(depth));
      skip_space();
      if (pos_ < s_.size() && s_[pos_] == ',') {
        ++pos_;
        continue;
      }
      if (pos_ < s_.size() && s_[pos_] == ']') {
        ++pos_;
        return;
      }
      error("expected ',' or ']' in an array");
    }
  }

  static void append_utf8(std::string* out, unsigned cp) {
    if (cp < 0x80) {
      out->push_back(static_cast<char>(cp));
    } else if (cp < 0x800) {
      out->push_back(static_cast<char>(0xC0 | (cp >> 6)));
      out->push_back(static_cast<char>(0x80 | (cp & 0x3F)));
    } else if (cp < 0x10000) {
      out->push_back(static_cast<char>(0xE0 | (cp >> 12)));
      out->push_back(static_cast<char>(0x80 | ((cp >> 6) & 0x3F)));
      out->push_back(static_cast<char>(0x80 | (cp & 0x3F)));
    } else {
      out->push_back(static_cast<char>(0xF0 | (cp >> 18)));
      out->push_back(static_cast<char>(0x80 | ((cp >> 12) & 0x3F)));
      out->push_back(static_cast<char>(0x80 | ((cp >> 6) & 0x3F)));
      out->push_back(static_cast<char>(0x80 | (cp & 0x3F)));
    }
  }

  unsigned hex4() {
    if (pos_ + 4 > s_.size()) error("a \\u escape needs four hex digits");
    unsigned v = 0;
    for (int i = 0; i < 4; ++i) {
      const char c = s_[pos_++];
      v <<= 4;
      if (c >= '0' && c <= '9')
        v |= c - '0';
      else if (c >= 'a' && c <= 'f')
        v |= c - 'a' + 10;
      else if (c >= 'A' && c <= 'F')
        v |= c - 'A' + 10;
      else
        error("a \\u escape needs four hex digits");
    }
    return v;
  }

  std::string string() {
    ++pos_;  // "
    std::string out;
    for (;;) {
      if (pos_ >= s_.size()) error("a string is not closed");
      const char c = s_[pos_++];
      if (c == '"') return out;
      if (static_cast<unsigned char>(c) < 0x20) error("a control character inside a string");
      if (c != '\\') {
        out.push_back(c);
        continue;
      }
      if (pos_ >= s_.size()) error("a string is not closed");
      const char e = s_[pos_++];
      switch (e) {
        case '"':
          out.push_back('"');
          break;
        case '\\':
          out.push_back('\\');
          break;
        case '/':
          out.push_back('/');
          break;
        case 'b':
          out.push_back('\b');
          break;
        case 'f':
          out.push_back('\f');
          break;
        case 'n':
          out.push_back('\n');
          break;
        case 'r':
          out.push_back('\r');
          break;
        case 't':
          out.push_back('\t');
          break;
        case 'u': {
          unsigned cp = hex4();
          if (cp >= 0xD800 && cp < 0xDC00) {
            if (!(pos_ + 2 <= s_.size() && s_[pos_] == '\\' && s_[pos_ + 1] == 'u'))
              error("a lone UTF-16 surrogate in a \\u escape");
            pos_ += 2;
            const unsigned lo = hex4();
            if (lo < 0xDC00 || lo >= 0xE000) error("a lone UTF-16 surrogate in a \\u escape");
            cp = 0x10000 + ((cp - 0xD800) << 10) + (lo - 0xDC00);
          } else if (cp >= 0xDC00 && cp < 0xE000) {
            error("a lone UTF-16 surrogate in a \\u escape");
          }
          append_utf8(&out, cp);
          break;
        }
        default:
          error(std::string("unknown escape '\\") + e + "'");
      }
    }
  }

  double number() {
    const std::size_t begin = pos_;
    // RFC 8259 grammar: -? (0 | [1-9][0-9]*) (. [0-9]+)? ([eE] [+-]? [0-9]+)?
    auto digits = [&] {
      const std::size_t d = pos_;
      while (pos_ < s_.size() && s_[pos_] >= '0' && s_[pos_] <= '9') ++pos_;
      return pos_ - d;
    };
    if (s_[pos_] == '-') ++pos_;
    if (pos_ < s_.size() && s_[pos_] == '0')
      ++pos_;
    else if (digits() == 0)
      error("a malformed number");
    if (pos_ < s_.size() && s_[pos_] == '.') {
      ++pos_;
      if (digits() == 0) error("a malformed number (no digit after '.')");
    }
    if (pos_ < s_.size() && (s_[pos_] == 'e' || s_[pos_] == 'E')) {
      ++pos_;
      if (pos_ < s_.size() && (s_[pos_] == '+' || s_[pos_] == '-')) ++pos_;
      if (digits() == 0) error("a malformed number (no exponent digits)");
    }
    double v = 0;
    const auto r = std::from_chars(s_.data() + begin, s_.data() + pos_, v);
    if (r.ec != std::errc() || !std::isfinite(v))
      error("number " + s_.substr(begin, pos_ - begin) + " is out of range");
    return v;
  }

  const std::string& s_;
  const std::string& origin_;
  std::size_t pos_ = 0;
  int line_ = 1;
};

}  // namespace

const JsonValue* JsonValue::find(const std::string& key) const {
  for (const auto& m : members)
    if (m.first == key) return &m.second;
  return nullptr;
}

const char* json_kind_name(JsonValue::Kind kind) {
  switch (kind) {
    case JsonValue::Kind::Null:
      return "null";
    case JsonValue::Kind::Bool:
      return "a boolean";
    case JsonValue::Kind::Number:
      return "a number";
    case JsonValue::Kind::String:
      return "a string";
    case JsonValue::Kind::Array:
      return "an array";
    case JsonValue::Kind::Object:
      return "an object";
  }
  return "?";
}

JsonValue json_parse(const std::string& text, const std::string& origin) {
  if (text.size() > kJsonMaxBytes)
    fail(ErrorKind::Parse, origin, ": ", text.size(), " bytes, more than the limit of ",
         kJsonMaxBytes);
  return Parser(text, origin).document();
}

JsonValue json_read_file(const std::string& path) {
  struct stat st;
  if (::stat(path.c_str(), &st) != 0) fail(ErrorKind::Io, path, ": cannot open (no such file)");
  if (!S_ISREG(st.st_mode)) fail(ErrorKind::Io, path, ": not a regular file");
  if (static_cast<unsigned long long>(st.st_size) > kJsonMaxBytes)
    fail(ErrorKind::Io, path, ": ", static_cast<long long>(st.st_size),
         " bytes, more than the limit of ", kJsonMaxBytes);
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(ErrorKind::Io, path, ": cannot open");
  std::string text;
  text.resize(static_cast<std::size_t>(st.st_size));
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  if (in.gcount() != static_cast<std::streamsize>(text.size()))
    fail(ErrorKind::Io, path, ": read ", in.gcount(), " of ", text.size(), " bytes");
  // a file that grew after stat is refused rather than read in part
  if (in.peek() != std::char_traits<char>::eof())
    fail(ErrorKind::Io, path, ": changed while it was read");
  return json_parse(text, path);
}

}  // namespace aerial
