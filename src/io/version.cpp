#include "saco/io/version.hpp"

namespace saco {

std::string_view version() { return SACO_VERSION; }

}  // namespace saco
