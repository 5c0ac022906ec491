#pragma once
// One owner per bench folder: `saco bench --out DIR` and `saco bench --resume DIR` take an
// exclusive flock(2) on DIR/.lock before they look at the folder and keep it until they end, so
// a second process on the same folder is refused at once instead of truncating or redoing the
// first one's runs. The kernel drops the lock when its holder ends, however it ends (exit, kill
// -9, crash): a stale lock file needs no cleaning, and the file is never deleted (deleting a
// lock file that another process has open would let a third one lock a new file beside it).

#include <sys/types.h>
#include <string>

#include "saco/core/error.hpp"

namespace saco::experiment {

/// The folder is owned by another process. what(): "'DIR' is in use by another saco bench (pid
/// N): ..." when the pid in the lock file is running, else a message that does not claim a
/// live holder.
class FolderInUseError : public Error {
  public:
    FolderInUseError(const std::string& message, pid_t holder) : Error(message), holder_(holder) {}
    /// The pid the lock file names (0 when it names none).
    pid_t holder() const { return holder_; }

  private:
    pid_t holder_;
};

/// The name of the lock file in a bench folder.
inline constexpr const char* kBenchLockFile = ".lock";

/// Exclusive ownership of a bench folder, held while the object lives (move-only).
class BenchFolderLock {
  public:
    enum class Mode {
        /// A fresh bench (`--out DIR`): the folder is created when missing.
        Create,
        /// A resumed bench (`--resume DIR`): the folder must exist. A folder that holds neither
        /// a lock file nor any bench file (header.json, runs.jsonl.part, runs.jsonl) is refused
        /// without creating anything in it.
        Resume,
    };

    /// Takes the lock: opens (O_CREAT) DIR/.lock, flock(LOCK_EX | LOCK_NB), then writes this
    /// process's pid into it. Throws FolderInUseError when another process holds it,
    /// ConfigError when a folder to resume does not exist or holds no bench, IoError when the
    /// folder or the lock file cannot be created or locked.
    BenchFolderLock(const std::string& dir, Mode mode);
    ~BenchFolderLock();
    BenchFolderLock(BenchFolderLock&& other) noexcept;
    BenchFolderLock& operator=(BenchFolderLock&& other) noexcept;
    BenchFolderLock(const BenchFolderLock&) = delete;
    BenchFolderLock& operator=(const BenchFolderLock&) = delete;

    /// The lock file's path.
    const std::string& path() const { return path_; }

  private:
    std::string path_;
    int fd_ = -1;
};

}  // namespace saco::experiment
