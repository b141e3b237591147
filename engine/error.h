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

}  // namespace raio
