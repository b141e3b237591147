// The one error type of library code: where (a file, an object, a flag) and what went wrong.
// Only apps/ prints it and chooses an exit code.
#pragma once
#include <stdexcept>
#include <string>

namespace raio {

class Error : public std::runtime_error {
 public:
  Error(std::string where, const std::string& what)
      : std::runtime_error(where.empty() ? what : where + ": " + what), where_(std::move(where)) {}
  const std::string& where() const noexcept { return where_; }

 private:
  std::string where_;
};

// A command line asking for something that cannot be: an unknown name or a value out of
// range. The apps exit with 2 for it (the usage-error convention), 1 for every other Error.
class UsageError : public Error {
 public:
  using Error::Error;
};

}  // namespace raio
