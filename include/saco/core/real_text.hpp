#pragma once
// Reading a real number from text, the one way every option and parameter does: std::from_chars
// (locale-independent), with a number too large or too small for a double told apart from text
// that is not a number at all.

#include <string>
#include <string_view>

namespace saco {

enum class RealText {
    Ok,          ///< a number (subnormals such as 1e-320 included; also inf and nan)
    NotANumber,  ///< not a whole decimal real ("abc", "1.5x", "")
    TooLarge,    ///< a number beyond a double's range (1e400)
    TooSmall,    ///< a number other than 0 that a double rounds to 0 (1e-400)
};

/// Parses all of `text` as a decimal real (an optional leading '+', then from_chars' general
/// syntax). On Ok, `value` holds it.
RealText parse_real(std::string_view text, double& value);

/// "'1e400' is not a number" and the like for a status other than Ok: what a message says of
/// the text.
std::string real_text_problem(std::string_view text, RealText status);

}  // namespace saco
