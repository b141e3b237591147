// What this build of Raio is: the version, the commit it was built from and how it was built,
// for --version, EXR metadata and the Python module.
#pragma once
#include <string>

namespace raio {

std::string version();       // "0.1.0"
std::string git_revision();  // "466b87d1a2b3" (+ "-dirty"), "unknown" outside a git checkout
std::string build_type();    // "Release"
std::string compiler();      // "GNU 12.2.0"
std::string sanitizers();    // "address,undefined" or "" (tools/dev.sh sanitize)

}  // namespace raio
