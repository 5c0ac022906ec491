#include "saco/core/real_text.hpp"

#include <algorithm>
#include <charconv>
#include <system_error>

namespace saco {

RealText parse_real(std::string_view text, double& value) {
    const char* first = text.data();
    const char* last = first + text.size();
    if (first != last && *first == '+') ++first;
    if (first == last || *first == '+') return RealText::NotANumber;
    double v = 0.0;
    const auto [ptr, ec] = std::from_chars(first, last, v);
    if (ptr != last) return RealText::NotANumber;
    if (ec == std::errc::result_out_of_range) {
        // from_chars matched all of it, so it is a number: its decimal magnitude (the digits
        // before the point from the first non-zero one, plus the exponent) tells overflow from
        // underflow.
        const std::string_view t(first, static_cast<std::size_t>(last - first));
        const std::size_t e = t.find_first_of("eE");
        const std::string_view digits = t.substr(0, e);
        long long exponent = 0;
        if (e != std::string_view::npos) {
            std::string_view x = t.substr(e + 1);
            if (!x.empty() && x.front() == '+') x.remove_prefix(1);
            const auto [p, xec] = std::from_chars(x.data(), x.data() + x.size(), exponent);
            (void)p;
            if (xec == std::errc::result_out_of_range)
                exponent = !x.empty() && x.front() == '-' ? -(1LL << 40) : (1LL << 40);
        }
        const std::size_t point = std::min(digits.find('.'), digits.size());
        const std::size_t lead = std::min(digits.find_first_of("123456789"), digits.size());
        const long long magnitude = lead < point ? static_cast<long long>(point - lead)
                                                 : -static_cast<long long>(lead - point - 1);
        return magnitude + exponent > 0 ? RealText::TooLarge : RealText::TooSmall;
    }
    if (ec != std::errc()) return RealText::NotANumber;
    value = v;
    return RealText::Ok;
}

std::string real_text_problem(std::string_view text, RealText status) {
    const std::string quoted = "'" + std::string(text) + "'";
    switch (status) {
        case RealText::Ok:
            break;
        case RealText::NotANumber:
            return quoted + " is not a number";
        case RealText::TooLarge:
            return quoted + " is out of range (beyond +-1.8e308)";
        case RealText::TooSmall:
            return quoted + " is too small (under 4.9e-324, it would be 0)";
    }
    return quoted;
}

}  // namespace saco
