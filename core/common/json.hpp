// A small bounded JSON reader (RFC 8259) for the library's own configuration files (camera
// profiles: docs/camera_profile.md). Bounded before anything is built: the text is at most
// kJsonMaxBytes, nesting at most kJsonMaxDepth, so a hostile file cannot exhaust the stack or
// memory. Objects keep their keys in file order and refuse a key given twice. Every error is
// ErrorKind::Parse and names the origin (the file) and the line.
#pragma once

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace aerial {

constexpr std::size_t kJsonMaxBytes = 4u << 20;  // 4 MiB: a 3 × 65536 table fits
constexpr int kJsonMaxDepth = 16;                // objects and arrays nested

struct JsonValue {
  enum class Kind { Null, Bool, Number, String, Array, Object };
  Kind kind = Kind::Null;
  bool boolean = false;
  double number = 0;
  std::string string;
  std::vector<JsonValue> items;                            // Array
  std::vector<std::pair<std::string, JsonValue>> members;  // Object, in file order
  int line = 1;                                            // where the value starts

  // The member named key, or nullptr.
  const JsonValue* find(const std::string& key) const;
};

// "object", "array", "number", …: for messages.
const char* json_kind_name(JsonValue::Kind kind);

// Parses text (origin names it in messages: a path, or "JSON text").
JsonValue json_parse(const std::string& text, const std::string& origin);

// Reads a regular file of at most kJsonMaxBytes (Io naming the path otherwise) and parses it.
JsonValue json_read_file(const std::string& path);

}  // namespace aerial
