#include "version.h"

#include "raio_build_info.h"  // generated on every build: RAIO_GIT_REVISION

namespace raio {

std::string version() { return RAIO_VERSION_STRING; }
std::string git_revision() { return RAIO_GIT_REVISION; }
std::string build_type() { return RAIO_BUILD_TYPE; }
std::string compiler() { return RAIO_COMPILER; }
std::string sanitizers() { return RAIO_SANITIZERS; }

}  // namespace raio
