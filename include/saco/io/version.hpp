#pragma once

#include <string_view>

namespace saco {

/// The saco release version ("0.1.0").
std::string_view version();

}  // namespace saco
