#include "intentnav/sim/can/pty_pair.h"

#include <fcntl.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <string>

namespace intentnav::can {

Status OpenPtyPair(int* master, int* slave) {
  if (master == nullptr || slave == nullptr)
    return Status(StatusCode::kNullArgument, "pty: master or slave output is NULL");
  const int m = posix_openpt(O_RDWR | O_NOCTTY);
  if (m < 0 || grantpt(m) != 0 || unlockpt(m) != 0 || ptsname(m) == nullptr) {
    const std::string why = std::strerror(errno);
    if (m >= 0) ::close(m);
    return Status(StatusCode::kIo, "pty: cannot open a pseudo-terminal pair: " + why);
  }
  const int s = ::open(ptsname(m), O_RDWR | O_NOCTTY);
  if (s < 0) {
    const std::string why = std::strerror(errno);
    ::close(m);
    return Status(StatusCode::kIo, "pty: cannot open the slave: " + why);
  }
  // Raw on both sides: no echo, no CR translation (slcan lines end in CR).
  for (int fd : {m, s}) {
    termios tio{};
    if (tcgetattr(fd, &tio) == 0) {
      cfmakeraw(&tio);
      tcsetattr(fd, TCSANOW, &tio);
    }
  }
  *master = m;
  *slave = s;
  return Status::Ok();
}

}  // namespace intentnav::can
