#include "clients/ubx2log/byte_source.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace canyon {
namespace {

std::optional<speed_t> speedOf(int baud) {
  switch (baud) {
    case 9600: return B9600;
    case 19200: return B19200;
    case 38400: return B38400;
    case 57600: return B57600;
    case 115200: return B115200;
    case 230400: return B230400;
    case 460800: return B460800;
    case 921600: return B921600;
    default: return std::nullopt;
  }
}

std::optional<Refusal> makeRaw(int fd, int baud) {
  const auto speed = speedOf(baud);
  if (!speed)
    return Refusal{RefusalCode::InvalidValue,
                   fmt::format("baud rate {} is not one of 9600, 19200, 38400, 57600, 115200, 230400, 460800, 921600", baud)};
  termios t{};
  if (tcgetattr(fd, &t) != 0)
    return Refusal{RefusalCode::InvalidValue, fmt::format("cannot read the terminal settings: {}", std::strerror(errno))};
  cfmakeraw(&t);
  t.c_cflag |= CLOCAL | CREAD;
  t.c_cflag &= ~(CSTOPB | PARENB | CRTSCTS);
  t.c_cc[VMIN] = 1;   // block until at least one byte
  t.c_cc[VTIME] = 0;
  cfsetispeed(&t, *speed);
  cfsetospeed(&t, *speed);
  if (tcsetattr(fd, TCSANOW, &t) != 0)
    return Refusal{RefusalCode::InvalidValue,
                   fmt::format("cannot set the terminal to raw {} baud: {}", baud, std::strerror(errno))};
  return std::nullopt;
}

}  // namespace

OrRefusal<ByteSource> ByteSource::open(const std::string& path, int baud) {
  if (path == "-") return ByteSource(STDIN_FILENO, false, isatty(STDIN_FILENO) == 1);
  const int fd = ::open(path.c_str(), O_RDONLY | O_NOCTTY);
  if (fd < 0) return Refusal{RefusalCode::InvalidValue, fmt::format("{}: cannot open: {}", path, std::strerror(errno))};
  const bool terminal = isatty(fd) == 1;
  if (terminal) {
    if (auto refused = makeRaw(fd, baud)) {
      ::close(fd);
      return Refusal{refused->code, fmt::format("{}: {}", path, refused->reason)};
    }
  }
  return ByteSource(fd, true, terminal);
}

ByteSource::ByteSource(ByteSource&& other) noexcept
    : fd_(other.fd_), owned_(other.owned_), terminal_(other.terminal_) {
  other.fd_ = -1;
  other.owned_ = false;
}

ByteSource::~ByteSource() {
  if (owned_ && fd_ >= 0) ::close(fd_);
}

OrRefusal<long> ByteSource::read(std::uint8_t* buffer, std::size_t size) {
  const ssize_t n = ::read(fd_, buffer, size);
  if (n >= 0) return static_cast<long>(n);
  if (errno == EINTR) return -1L;
  return Refusal{RefusalCode::InvalidValue, std::strerror(errno)};
}

}  // namespace canyon
