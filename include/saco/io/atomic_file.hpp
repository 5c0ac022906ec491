#pragma once
// Output files are written to a temporary name beside the target and renamed into place, so a
// failure leaves the old file or nothing, never a half-written one.

#include <functional>
#include <iosfwd>
#include <string>

namespace saco {

/// A temporary file beside `target`; commit() renames it over the target, the destructor
/// removes it if commit() was not reached. Throws IoError when the folder is not writable.
class AtomicOutput {
  public:
    explicit AtomicOutput(std::string target);
    ~AtomicOutput();
    AtomicOutput(const AtomicOutput&) = delete;
    AtomicOutput& operator=(const AtomicOutput&) = delete;

    const std::string& temp_path() const { return temp_; }
    const std::string& target() const { return target_; }
    /// Renames the temporary file to the target. Throws IoError on failure.
    void commit();

  private:
    std::string target_;
    std::string temp_;
    bool committed_ = false;
};

/// Writes `target` atomically with the text produced by `write`. "-" writes to stdout.
void write_text_file(const std::string& target, const std::function<void(std::ostream&)>& write);

}  // namespace saco
