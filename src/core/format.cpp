#include "saco/core/format.hpp"

#include <algorithm>
#include <clocale>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <string_view>

namespace saco {
namespace {

/// One conversion of `spec` (with its '*' values) as text, in the current locale.
template <class T>
std::string convert(const std::string& spec, int stars, const int* star, T value) {
    const auto run = [&](char* out, std::size_t n) {
        if (stars == 0) return std::snprintf(out, n, spec.c_str(), value);
        if (stars == 1) return std::snprintf(out, n, spec.c_str(), star[0], value);
        return std::snprintf(out, n, spec.c_str(), star[0], star[1], value);
    };
#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wformat-nonliteral"
#endif
    const int n = run(nullptr, 0);
    std::string text(static_cast<std::size_t>(std::max(n, 0)), '\0');
    if (n > 0) run(text.data(), text.size() + 1);
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif
    return text;
}

}  // namespace

int vformat_c(char* buf, std::size_t size, const char* format, std::va_list args) {
    const char* point = std::localeconv()->decimal_point;
    if (point == nullptr || std::strcmp(point, ".") == 0)
        return std::vsnprintf(buf, size, format, args);  // the usual case: nothing to mend
    const std::string_view dp(point);
    std::string out;
    for (const char* p = format; *p != '\0';) {
        if (*p != '%') {
            out += *p++;
            continue;
        }
        const char* start = p++;
        if (*p == '%') {
            out += '%';
            ++p;
            continue;
        }
        int star[2] = {0, 0};
        int stars = 0;
        while (*p != '\0' && std::strchr("-+ #0'", *p) != nullptr) ++p;
        if (*p == '*') {
            star[stars++] = va_arg(args, int);
            ++p;
        }
        while (*p >= '0' && *p <= '9') ++p;
        if (*p == '.') {
            ++p;
            if (*p == '*') {
                star[stars++] = va_arg(args, int);
                ++p;
            }
            while (*p >= '0' && *p <= '9') ++p;
        }
        const char* length = p;
        while (*p != '\0' && std::strchr("hljztL", *p) != nullptr) ++p;
        const std::string_view len(length, static_cast<std::size_t>(p - length));
        if (*p == '\0') break;  // a cut-off specification: printed as far as it is whole
        const char conv = *p++;
        const std::string spec(start, p);
        std::string piece;
        switch (conv) {
            case 'd':
            case 'i':
            case 'o':
            case 'u':
            case 'x':
            case 'X':
            case 'c':
                if (len == "ll" || len == "j")
                    piece = convert(spec, stars, star, va_arg(args, long long));
                else if (len == "l" || len == "z" || len == "t")
                    piece = convert(spec, stars, star, va_arg(args, long));
                else
                    piece = convert(spec, stars, star, va_arg(args, int));
                break;
            case 'f':
            case 'F':
            case 'e':
            case 'E':
            case 'g':
            case 'G':
            case 'a':
            case 'A': {
                piece = len == "L" ? convert(spec, stars, star, va_arg(args, long double))
                                   : convert(spec, stars, star, va_arg(args, double));
                // One number: its only decimal point is the radix.
                if (const auto at = piece.find(dp); at != std::string::npos)
                    piece.replace(at, dp.size(), ".");
                break;
            }
            case 's':
                piece = convert(spec, stars, star, va_arg(args, const char*));
                break;
            case 'p':
                piece = convert(spec, stars, star, va_arg(args, void*));
                break;
            default:  // %n and unknown conversions are not used by saco
                piece = spec;
                break;
        }
        out += piece;
    }
    if (size > 0) {
        const std::size_t n = std::min(out.size(), size - 1);
        std::memcpy(buf, out.data(), n);
        buf[n] = '\0';
    }
    return static_cast<int>(out.size());
}

int format_c(char* buf, std::size_t size, const char* format, ...) {
    std::va_list args;
    va_start(args, format);
    const int n = vformat_c(buf, size, format, args);
    va_end(args);
    return n;
}

}  // namespace saco
