#include "intentnav/config/echo.h"

namespace intentnav::config {
namespace {

void AppendEscaped(unsigned char c, bool quote_special, std::string* out) {
  static const char kHex[] = "0123456789abcdef";
  const bool special = quote_special && (c == '\\' || c == '\'');
  if (c >= 0x20 && c < 0x7f && !special) {
    out->push_back(static_cast<char>(c));
  } else if (special) {
    out->push_back('\\');
    out->push_back(static_cast<char>(c));
  } else {
    out->append("\\x");
    out->push_back(kHex[c >> 4]);
    out->push_back(kHex[c & 15]);
  }
}

}  // namespace

std::string Echo(std::string_view text, std::size_t max_bytes) {
  std::string out = "'";
  const std::size_t n = text.size() < max_bytes ? text.size() : max_bytes;
  for (std::size_t i = 0; i < n; ++i)
    AppendEscaped(static_cast<unsigned char>(text[i]), true, &out);
  out += text.size() > max_bytes ? "'..." : "'";
  return out;
}

std::string Printable(std::string_view text, std::size_t max_bytes) {
  std::string out;
  const std::size_t n = text.size() < max_bytes ? text.size() : max_bytes;
  for (std::size_t i = 0; i < n; ++i)
    AppendEscaped(static_cast<unsigned char>(text[i]), false, &out);
  if (text.size() > max_bytes) out += "...";
  return out;
}

}  // namespace intentnav::config
