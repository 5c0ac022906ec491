#pragma once
// Error policy: bad input and configuration are exceptions derived from saco::Error;
// planning outcomes (no path, budget exhausted) are statuses in PlanResult, never exceptions.

#include <cassert>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace saco {

/// Base of every exception saco throws for bad input or configuration.
class Error : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

/// A malformed input file. what() reads "file:line: problem" (line 0 = whole file).
class ParseError : public Error {
  public:
    ParseError(std::string file, std::int64_t line, const std::string& problem)
        : Error(line > 0 ? file + ":" + std::to_string(line) + ": " + problem
                         : file + ": " + problem),
          file_(std::move(file)),
          line_(line) {}
    const std::string& file() const { return file_; }
    std::int64_t line() const { return line_; }

  private:
    std::string file_;
    std::int64_t line_;
};

/// An unknown planner or parameter, an out-of-range value, an inconsistent option.
class ConfigError : public Error {
  public:
    using Error::Error;
};

/// A file that cannot be opened, read or written.
class IoError : public Error {
  public:
    using Error::Error;
};

/// A request that would exceed a resource limit (map cells, memory); refused before allocating.
class LimitError : public Error {
  public:
    using Error::Error;
};

}  // namespace saco

/// Broken invariants: active in Debug and sanitizer builds, compiled out in Release.
#ifdef NDEBUG
#define SACO_ASSERT(cond) ((void)0)
#else
#define SACO_ASSERT(cond) assert(cond)
#endif
