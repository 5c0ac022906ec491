#pragma once
// printf-style formatting with a '.' decimal point whatever the C locale: a program that embeds
// saco (Python after locale.setlocale, a host calling setlocale(LC_ALL, "de_DE.UTF-8")) must
// not turn 28.63 into "28,63" in saco's files, documents and messages.

#include <cstdarg>
#include <cstddef>

namespace saco {

/// As std::snprintf, but every floating conversion (%f %e %g %a and their upper-case forms)
/// writes the C locale's '.'; without the grouping flag (') numbers are otherwise unaffected by
/// the locale. Returns the length of the whole text, as snprintf.
#if defined(__GNUC__)
__attribute__((format(printf, 3, 4)))
#endif
int format_c(char* buf, std::size_t size, const char* format, ...);

int vformat_c(char* buf, std::size_t size, const char* format, std::va_list args);

}  // namespace saco
