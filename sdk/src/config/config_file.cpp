#include "intentnav/config/config_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "intentnav/config/echo.h"

namespace intentnav::config {
namespace {

// Closes the descriptor on every return path.
struct FileDescriptor {
  int fd = -1;
  ~FileDescriptor() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

Status ReadConfigFile(const std::string& path, std::string* text) {
  if (text == nullptr) return Status(StatusCode::kNullArgument, "text output is NULL");
  const std::string name = "configuration file " + Echo(path);
  // O_NONBLOCK: opening a FIFO without a writer returns at once instead of blocking; the
  // file type is then checked on the open descriptor (no race with a rename).
  FileDescriptor file;
  file.fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (file.fd < 0)
    return Status(StatusCode::kIo, "cannot open " + name + ": " + std::strerror(errno));
  struct stat st {};
  if (::fstat(file.fd, &st) != 0) {
    return Status(StatusCode::kIo, "cannot stat " + name + ": " + std::strerror(errno));
  }
  if (!S_ISREG(st.st_mode)) {
    return Status(StatusCode::kConfigFileRejected, name + " is not a regular file");
  }
  if (st.st_size < 0 || static_cast<unsigned long long>(st.st_size) > kMaxConfigFileBytes) {
    return Status(StatusCode::kConfigFileRejected,
                  name + " is " + std::to_string(static_cast<long long>(st.st_size)) +
                      " bytes, above the limit of " + std::to_string(kMaxConfigFileBytes));
  }
  // The file may grow after fstat: read at most one byte past the limit to notice.
  std::string out;
  out.reserve(static_cast<std::size_t>(st.st_size));
  char chunk[4096];
  for (;;) {
    const ssize_t n = ::read(file.fd, chunk, sizeof chunk);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return Status(StatusCode::kIo, "cannot read " + name + ": " + std::strerror(errno));
    if (n == 0) break;
    out.append(chunk, static_cast<std::size_t>(n));
    if (out.size() > kMaxConfigFileBytes) {
      return Status(StatusCode::kConfigFileRejected, name + " grew above the limit of " +
                                                         std::to_string(kMaxConfigFileBytes) +
                                                         " bytes while it was read");
    }
  }
  *text = std::move(out);
  return Status::Ok();
}

}  // namespace intentnav::config
