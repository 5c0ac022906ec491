#include "saco/io/atomic_file.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <random>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "saco/core/error.hpp"

namespace saco {

namespace {

std::string folder_of(const std::string& path) {
    const auto slash = path.find_last_of('/');
    if (slash == std::string::npos) return ".";
    return slash == 0 ? "/" : path.substr(0, slash);
}

}  // namespace

AtomicOutput::AtomicOutput(std::string target) : target_(std::move(target)) {
    if (target_.empty()) throw IoError("output file name is empty");
    // mkstemp gives a unique name and proves the folder writable before any work is done.
    std::string pattern = target_ + ".tmp-XXXXXX";
    const int fd = ::mkstemp(pattern.data());
    if (fd < 0) {
        throw IoError("cannot write '" + target_ + "': " + std::strerror(errno) + " (folder '" +
                      folder_of(target_) + "')");
    }
    // mkstemp creates the file 0600; give the result the permissions a plain open would.
    const mode_t mask = ::umask(0);
    ::umask(mask);
    ::fchmod(fd, 0666 & ~mask);
    ::close(fd);
    temp_ = pattern;
}

AtomicOutput::~AtomicOutput() {
    if (!committed_ && !temp_.empty()) std::remove(temp_.c_str());
}

void AtomicOutput::commit() {
    if (std::rename(temp_.c_str(), target_.c_str()) != 0) {
        throw IoError("cannot write '" + target_ + "': " + std::strerror(errno));
    }
    committed_ = true;
}

void write_text_file(const std::string& target, const std::function<void(std::ostream&)>& write) {
    if (target == "-") {
        write(std::cout);
        std::cout.flush();
        return;
    }
    AtomicOutput out(target);
    {
        std::ofstream file(out.temp_path(), std::ios::binary | std::ios::trunc);
        if (!file) throw IoError("cannot write '" + target + "'");
        write(file);
        file.flush();
        if (!file) throw IoError("cannot write '" + target + "': write failed");
    }
    out.commit();
}

}  // namespace saco
