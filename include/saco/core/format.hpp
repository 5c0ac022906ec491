#pragma once
#include "saco/core/format.hpp"
// printf-style formatting with a '.' decimal point whatever the C locale: a program that embeds
#include "saco/core/format.hpp"
// saco (Python after locale.setlocale, a host calling setlocale(LC_ALL, "de_DE.UTF-8")) must
#include "saco/core/format.hpp"
// not turn 28.63 into "28,63" in saco's files, documents and messages.
#include "saco/core/format.hpp"

#include <cstdarg>
#include <cstddef>
#include "saco/core/format.hpp"

#include "saco/core/format.hpp"
namespace saco {
#include "saco/core/format.hpp"

#include "saco/core/format.hpp"
/// As std::snprintf, but every floating conversion (%f %e %g %a and their upper-case forms)
#include "saco/core/format.hpp"
/// writes the C locale's '.'; without the grouping flag (') numbers are otherwise unaffected by
#include "saco/core/format.hpp"
/// the locale. Returns the length of the whole text, as snprintf.
#include "saco/core/format.hpp"
#if defined(__GNUC__)
#include "saco/core/format.hpp"
__attribute__((format(printf, 3, 4)))
#include "saco/core/format.hpp"
#endif
#include "saco/core/format.hpp"
int format_c(char* buf, std::size_t size, const char* format, ...);
#include "saco/core/format.hpp"

#include "saco/core/format.hpp"
int vformat_c(char* buf, std::size_t size, const char* format, std::va_list args);
#include "saco/core/format.hpp"

#include "saco/core/format.hpp"
}  // namespace saco
#include "saco/core/format.hpp"
