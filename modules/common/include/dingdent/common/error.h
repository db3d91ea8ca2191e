#pragma once
// Errors that reach the user. An InputError is bad input (a file, a config, an option):
// the command line prints "dingdent: error: <what>" and exits 2. Anything else escaping a
// command is a bug, but it is still reported on one line and never allowed to crash.
#include <stdexcept>
#include <string>

namespace dingdent {

class InputError : public std::runtime_error {
public:
  // `where` names the file (and position, when known); `problem` says what is wrong with it.
  InputError(const std::string& where, const std::string& problem)
      : std::runtime_error(where.empty() ? problem : where + ": " + problem),
        where_(where), problem_(problem) {}
  const std::string& where() const { return where_; }
  const std::string& problem() const { return problem_; }

private:
  std::string where_;
  std::string problem_;
};

}  // namespace dingdent
