#pragma once
// Splitting text into lines and lines into words, and parsing numbers without locale
// surprises. Internal to the io module.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace dingdent::io::detail {

// The lines of a text from `begin` on, one at a time: the bytes up to each '\n', without it
// (a '\r' before it stays: splitWords takes it for a space); the last line may lack its '\n'.
// The text must outlive the object.
class TextLines {
public:
  explicit TextLines(std::string_view text, std::size_t begin = 0) : text_(text), pos_(begin) {}
  // The next line into `line`; false at the end of the text.
  bool next(std::string_view& line) {
    if (pos_ >= text_.size()) return false;
    std::size_t end = text_.find('\n', pos_);
    complete_ = end != std::string_view::npos;
    if (!complete_) end = text_.size();
    line = text_.substr(pos_, end - pos_);
    pos_ = end + 1;
    ++number_;
    return true;
  }
  bool complete() const { return complete_; }      // the last line ended with '\n'
  std::size_t number() const { return number_; }   // the last line's number, 1 for the first
  std::size_t offset() const { return pos_; }      // where the next line starts

private:
  std::string_view text_;
  std::size_t pos_ = 0, number_ = 0;
  bool complete_ = false;
};

std::vector<std::string_view> splitWords(std::string_view line);

// Whole-token parses: false when the token is not exactly a number of that kind.
bool parseDouble(std::string_view token, double& value);  // accepts nan, inf, leading '+'
bool parseUnsigned(std::string_view token, std::uint64_t& value);
bool parseSigned(std::string_view token, std::int64_t& value);

}  // namespace dingdent::io::detail
