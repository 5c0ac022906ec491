#pragma once
// Output files: every file saco writes goes through here, so each output option treats its
// destination the same way (docs/hardening.md, "Output files"):
// - a regular file, or a name that does not exist yet: written to a temporary file in the same
//   folder and renamed over it, so a failure leaves the old file or nothing, never half a file;
// - a symbolic link (also a chain of links, or a relative one): followed, and its final target
//   replaced as above (a dangling link: the file it names is created); the link stays a link;
// - a character device, FIFO or socket (/dev/null, a pipe, a terminal): written straight
//   through, with no temporary file and no rename;
// - "-", /dev/stdout, /dev/fd/N, /proc/self/fd/N: this process's open descriptor, written
//   straight through (a shell's `>> log` keeps appending);
// - a folder or a block device: refused with an IoError naming the path.
// A write error (a full disk, /dev/full) is an IoError naming the path, and the temporary file
// is removed. What a stream destination has already been handed cannot be taken back.
// The files of a bench folder are written with OutputLinks::Refuse: only a regular file (or a
// new one) at the name itself, never through a link. A process ended by a signal while a
// temporary file exists removes it first (remove_temporary_files, from the CLI's handler).

#include <functional>
#include <iosfwd>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace saco {

/// How an output path is written (see the top of this file).
enum class OutputKind {
    File,        ///< a regular file or a new one: temporary file + rename
    Stream,      ///< a character device, FIFO or socket: written straight through
    Descriptor,  ///< "-" (stdout) or /dev/fd/N: an open descriptor of this process
};

/// Where an output path leads, links followed.
struct OutputTarget {
    std::string path;      ///< as given
    std::string resolved;  ///< File, Stream: the file written or replaced; Descriptor: empty
    OutputKind kind = OutputKind::File;
    bool exists = false;  ///< File: the file exists (and is replaced)
    int fd = -1;          ///< Descriptor: the descriptor
};

/// Whether an output name may lead elsewhere.
enum class OutputLinks {
    Follow,  ///< the rules at the top of this file
    /// Only a regular file or a new one at the name itself: a link, device, FIFO or socket there
    /// is an IoError naming it (the files of a bench folder, never written through links).
    Refuse,
};

/// Follows `path` (links, relative links, chains) and says how it would be written, opening
/// and creating nothing. Throws IoError naming the path for an empty name, a folder, a block
/// device, a link loop, a descriptor not open for writing; with OutputLinks::Refuse, for
/// anything but a regular file or nothing at that very name.
OutputTarget resolve_output(const std::string& path, OutputLinks links = OutputLinks::Follow);

/// Throws IoError now when `path` could not be written later: what resolve_output refuses, a
/// missing or read-only folder, a device or FIFO without write permission. Opens nothing, so a
/// FIFO's reader sees nothing and no temporary file is left.
void check_output(const std::string& path);

/// One output option and the path given to it ("--json", "out.json").
struct NamedOutput {
    std::string option;
    std::string path;
};

/// Throws ConfigError naming both options when two outputs lead to the same destination (the
/// same file by another name: `./X`, a link to X, a hard link; the same FIFO, socket or
/// descriptor, "-" twice), where one would replace or interleave with the other. A character
/// device (/dev/null, a terminal) named by path may take several. Resolves as resolve_output
/// does, opening and creating nothing; an output it refuses is left to check_output.
void check_distinct_outputs(const std::vector<NamedOutput>& outputs);

/// True when `path` is "-" or leads to this process's standard output (/dev/stdout).
bool is_stdout(const std::string& path);

/// Whether AtomicOutput::commit() waits for a File's bytes to reach the disk (fsync) before
/// the rename, for every output of this process from now on (default: off). Off, the replace
/// is still atomic for every failure of the process (killed, out of memory, a write error): the
/// target is the old file or the whole new one; on, it is so after a crash of the system too.
/// The wait costs a one-shot query more than its planning (8 ms a file on this project's VMs),
/// so it is asked for (`saco plan --fsync`, `saco generate ... --fsync`; a bench always).
void set_sync_outputs(bool on);
bool sync_outputs();

/// One output being written. For a File, a temporary file beside the (resolved) target that
/// commit() renames over it and the destructor removes if commit() was not reached; otherwise
/// the destination itself, opened for writing (no O_TRUNC, no O_CREAT). A FIFO's open waits for
/// a reader, as a shell's redirection does. Throws IoError naming the path.
class AtomicOutput {
  public:
    explicit AtomicOutput(std::string target, OutputLinks links = OutputLinks::Follow);
    ~AtomicOutput();
    AtomicOutput(const AtomicOutput&) = delete;
    AtomicOutput& operator=(const AtomicOutput&) = delete;

    const std::string& target() const;
    const OutputTarget& destination() const;
    /// A buffered stream into the output. A write error sets badbit; commit() reports it.
    std::ostream& stream();
    /// Writes `bytes` now. Throws IoError on failure.
    void write(std::string_view bytes);
    /// Flushes and closes; a File is synced (when sync_outputs()) and renamed over its target.
    /// Throws IoError on any failure (and the temporary file is removed).
    void commit();

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

/// Writes `target` with the text produced by `write`, by the rules above ("-" is stdout).
void write_text_file(const std::string& target, const std::function<void(std::ostream&)>& write,
                     OutputLinks links = OutputLinks::Follow);

/// Writes `target` with `bytes`, by the rules above ("-" is stdout).
void write_file(const std::string& target, std::string_view bytes,
                OutputLinks links = OutputLinks::Follow);

/// Moves the finished file `source` to `target` by the rules above: renamed over a File target
/// (copied when it is on another file system), copied into a stream (then `source` removed).
void move_file_into_place(const std::string& source, const std::string& target,
                          OutputLinks links = OutputLinks::Follow);

/// Removes the temporary file of every AtomicOutput not yet committed or discarded. Calls
/// nothing but unlink(2), takes no lock and allocates nothing: safe in a signal handler that
/// then ends the process (the outputs being written are lost; their targets are untouched).
/// At most kMaxTrackedOutputs outputs at once are tracked (more are written all the same).
void remove_temporary_files() noexcept;
inline constexpr int kMaxTrackedOutputs = 64;

}  // namespace saco
