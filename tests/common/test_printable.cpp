// Error lines quote bytes from damaged files: printableText escapes what a terminal or a log
// parser cannot take, quotedToken caps a token, errorLine caps the whole line.
#include <gtest/gtest.h>

#include <string>

#include "dingdent/common/printable.h"
#include "test_support.h"

namespace dingdent {
namespace {

TEST(Printable, PrintableUtf8IsKept) {
  EXPECT_EQ(printableText("plain ASCII, 3.5 mm"), "plain ASCII, 3.5 mm");
  EXPECT_EQ(printableText("Kotflügel 5 µm – ≥ 2 €"), "Kotflügel 5 µm – ≥ 2 €");
  EXPECT_EQ(printableText("\xF0\x9F\x9A\x97"), "\xF0\x9F\x9A\x97");  // U+1F697, four bytes
  EXPECT_EQ(printableText("a\\x41"), "a\\x41");                          // a backslash stays
}

TEST(Printable, ControlCharactersAreEscaped) {
  EXPECT_EQ(printableText(std::string("a\0b", 3)), "a\\x00b");
  EXPECT_EQ(printableText("line\nnext\r\t"), "line\\x0Anext\\x0D\\x09");
  EXPECT_EQ(printableText("\x1B[31mred"), "\\x1B[31mred");
  EXPECT_EQ(printableText("\x7F"), "\\x7F");
  EXPECT_EQ(printableText("\xC2\x85"), "\\xC2\\x85");            // U+0085, a C1 control
  EXPECT_EQ(printableText("\xE2\x80\xA8"), "\\xE2\\x80\\xA8");  // U+2028, a line separator
}

TEST(Printable, InvalidUtf8IsEscapedByteByByte) {
  EXPECT_EQ(printableText("\xFF\xFE"), "\\xFF\\xFE");
  EXPECT_EQ(printableText("\x80x"), "\\x80x");                    // a stray continuation
  EXPECT_EQ(printableText("\xC3"), "\\xC3");                      // cut off at the end
  EXPECT_EQ(printableText("\xC3(x"), "\\xC3(x");                  // a lead without continuation
  EXPECT_EQ(printableText("\xC0\xAF"), "\\xC0\\xAF");             // overlong '/'
  EXPECT_EQ(printableText("\xED\xA0\x80"), "\\xED\\xA0\\x80");    // a surrogate
  EXPECT_EQ(printableText("\xF4\x90\x80\x80"), "\\xF4\\x90\\x80\\x80");  // above U+10FFFF
}

TEST(Printable, QuotedTokensAreCapped) {
  EXPECT_EQ(quotedToken("1//x"), "'1//x'");
  const std::string long_token(500, 'z');
  const std::string quoted = quotedToken(long_token);
  EXPECT_EQ(quoted, "'" + std::string(kQuotedTokenChars, 'z') + "...'");
  // Escapes count as the characters they print, and are never cut in half.
  std::string ten_escapes;
  for (int i = 0; i < 10; ++i) ten_escapes += "\\x01";  // 40 characters: the cap
  EXPECT_EQ(quotedToken(std::string(100, '\x01')), "'" + ten_escapes + "...'");
  // Multi-byte characters are not cut either.
  const std::string umlauts = quotedToken(std::string(60, 'a') + "ü");
  EXPECT_TRUE(test::isPrintableLine(umlauts, kQuotedTokenChars + 5)) << umlauts;
  const std::string cut = printablePrefix("aaü", 2);
  EXPECT_EQ(cut, "aa...");
}

TEST(Printable, ErrorLineIsOnePrintableBoundedLine) {
  EXPECT_EQ(errorLine("scan.ply: empty"), "dingdent: error: scan.ply: empty");
  std::string damaged = "scan.obj: line 3: '";
  for (int i = 0; i < 4000; ++i) damaged += static_cast<char>(i % 256);
  damaged += "' is not a vertex reference";
  const std::string line = errorLine(damaged);
  EXPECT_TRUE(test::isPrintableLine(line, kErrorLineChars)) << line;
  EXPECT_EQ(line.rfind("dingdent: error: scan.obj: line 3: '", 0), 0u) << line;
  EXPECT_EQ(line.substr(line.size() - 3), "...");
  EXPECT_FALSE(test::isPrintableLine(damaged, 100000));  // the checker does see the damage
}

}  // namespace
}  // namespace dingdent
