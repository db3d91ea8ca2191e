#include "dingdent/common/printable.h"

#include <cstdint>
#include <cstdio>

namespace dingdent {
namespace {

// The length of the valid UTF-8 sequence at text[at] and its code point; 0 when the bytes
// there are not one (RFC 3629: no overlong forms, no surrogates, nothing above U+10FFFF).
std::size_t utf8Sequence(std::string_view text, std::size_t at, std::uint32_t& code) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[at + k]); };
  const unsigned char lead = byte(0);
  if (lead < 0x80) {
    code = lead;
    return 1;
  }
  std::size_t length = 0;
  std::uint32_t min = 0;
  if ((lead & 0xE0) == 0xC0) length = 2, code = lead & 0x1F, min = 0x80;
  else if ((lead & 0xF0) == 0xE0) length = 3, code = lead & 0x0F, min = 0x800;
  else if ((lead & 0xF8) == 0xF0) length = 4, code = lead & 0x07, min = 0x10000;
  else return 0;
  if (at + length > text.size()) return 0;
  for (std::size_t k = 1; k < length; ++k) {
    if ((byte(k) & 0xC0) != 0x80) return 0;
    code = (code << 6) | (byte(k) & 0x3F);
  }
  if (code < min || code > 0x10FFFF || (code >= 0xD800 && code <= 0xDFFF)) return 0;
  return length;
}

bool printableCode(std::uint32_t code) {
  if (code < 0x20 || code == 0x7F) return false;           // C0 controls, DEL
  if (code >= 0x80 && code < 0xA0) return false;           // C1 controls
  return code != 0x2028 && code != 0x2029;                 // line / paragraph separator
}

std::string escaped(unsigned char byte) {
  char text[5];
  std::snprintf(text, sizeof text, "\\x%02X", byte);
  return text;
}

// Appends the printable form of text, at most max_chars characters of it; returns false
// when something was left out.
bool appendPrintable(std::string_view text, std::size_t max_chars, std::string& out) {
  std::size_t chars = 0;
  for (std::size_t at = 0; at < text.size();) {
    std::uint32_t code = 0;
    const std::size_t length = utf8Sequence(text, at, code);
    const bool keep = length > 0 && printableCode(code);
    const std::size_t width = keep ? 1 : 4 * (length > 0 ? length : 1);
    if (chars + width > max_chars) return false;
    if (keep) {
      out.append(text.substr(at, length));
    } else {
      for (std::size_t k = 0; k < (length > 0 ? length : 1); ++k) out += escaped(static_cast<unsigned char>(text[at + k]));
    }
    chars += width;
    at += length > 0 ? length : 1;
  }
  return true;
}

}  // namespace

std::string printableText(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  appendPrintable(text, std::string_view::npos, out);
  return out;
}

std::string printablePrefix(std::string_view text, std::size_t max_chars) {
  std::string out;
  if (!appendPrintable(text, max_chars, out)) out += "...";
  return out;
}

std::string quotedToken(std::string_view token) { return "'" + printablePrefix(token, kQuotedTokenChars) + "'"; }

std::string errorLine(std::string_view message) {
  static constexpr std::string_view kPrefix = "dingdent: error: ";
  return std::string(kPrefix) + printablePrefix(message, kErrorLineChars - kPrefix.size() - 3);
}

}  // namespace dingdent
