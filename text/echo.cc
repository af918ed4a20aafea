#include "text/echo.h"

#include <charconv>
#include <cmath>
#include <cstdio>

namespace kickbench::text {

std::string OneLine(std::string_view value) {
  std::string out;
  out.reserve(value.size() + 24);
  for (size_t i = 0; i < value.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(value[i]);
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\t') {
      out += "\\t";
    } else if (c < 0x20 || c == 0x7F) {
      char hex[5];
      std::snprintf(hex, sizeof hex, "\\x%02x", c);
      out += hex;
    } else {
      out += static_cast<char>(c);
    }
  }
  return out;
}

std::string Echo(std::string_view value) {
  size_t shown = value.size();
  if (shown > kEchoMaxBytes) {
    shown = kEchoMaxBytes;
    // Never end inside a UTF-8 character: back off over its continuation bytes.
    while (shown > 0 && (static_cast<unsigned char>(value[shown]) & 0xC0) == 0x80) --shown;
  }
  std::string out = OneLine(value.substr(0, shown));
  if (shown < value.size()) out += "... (" + std::to_string(value.size()) + " bytes)";
  return out;
}

std::string Quote(std::string_view value) { return "'" + Echo(value) + "'"; }

std::string Number(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

}  // namespace kickbench::text
