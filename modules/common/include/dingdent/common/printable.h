#pragma once
// Text that came from a file, made fit for one line on a terminal or in a log. Error
// messages quote tokens of the input ("'...' is not a vertex reference"); from a damaged
// binary file those hold raw bytes (control characters, invalid UTF-8) that would garble
// a terminal or break a log parser. Everything printed as an error goes through here.
#include <cstddef>
#include <string>
#include <string_view>

namespace dingdent {

// `text` with every byte that is not part of a printable, valid UTF-8 character written as
// \xNN: C0 controls (newline and tab included, so the result is one line), DEL, C1
// controls, the line and paragraph separators, and bytes of no valid UTF-8 sequence
// (stray continuations, overlong forms, surrogates, beyond U+10FFFF). A backslash stays as it is.
std::string printableText(std::string_view text);

// As printableText, cut after `max_chars` characters of the result (never inside a
// character or an escape), followed by "..." when it was cut.
std::string printablePrefix(std::string_view text, std::size_t max_chars);

// A token from a file for an error message: in single quotes, printable, at most
// kQuotedTokenChars characters of it.
inline constexpr std::size_t kQuotedTokenChars = 40;
std::string quotedToken(std::string_view token);

// The line the command line prints for an error: "dingdent: error: <message>", printable,
// at most kErrorLineChars characters, without the newline.
inline constexpr std::size_t kErrorLineChars = 400;
std::string errorLine(std::string_view message);

}  // namespace dingdent
