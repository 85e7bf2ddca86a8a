// The fleet key file: open, fstat (regular file, mode & 077 == 0, size), read, wipe.
#include "link/key_file.hpp"

#include <fcntl.h>
#include <sodium.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

namespace usv::link {
namespace {

constexpr std::size_t kHexDigits = 2 * kKeyBytes;
constexpr std::size_t kMaxFileBytes = kHexDigits + 1;  // hex and a newline

// The path for a message: printable ASCII as is, anything else as \xNN, cut after 200 bytes.
std::string printable(const std::string& path) {
  std::string out;
  for (std::size_t i = 0; i < path.size() && i < 200; ++i) {
    const auto c = static_cast<unsigned char>(path[i]);
    if (c >= 0x20 && c < 0x7F) {
      out += static_cast<char>(c);
    } else {
      char buf[5];
      std::snprintf(buf, sizeof buf, "\\x%02X", c);
      out += buf;
    }
  }
  if (path.size() > 200) out += "...";
  return out;
}

KeyFileStatus fail(KeyFileStatus status, const std::string& path, const std::string& what, std::string& error) {
  error = printable(path) + ": " + what;
  return status;
}

// Closes the descriptor on every path out.
struct Fd {
  int fd;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

KeyFileStatus load_key_file(const std::string& path, FleetKey& key, std::string& error) {
  // O_NONBLOCK: opening a FIFO must not wait for a writer (it is refused as not regular below).
  Fd file{::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOCTTY | O_NONBLOCK)};
  if (file.fd < 0) {
    return fail(KeyFileStatus::kUnreadable, path, std::string("cannot open the key file: ") + std::strerror(errno),
                error);
  }
  struct stat st {};
  if (::fstat(file.fd, &st) != 0) {
    return fail(KeyFileStatus::kUnreadable, path, std::string("cannot stat the key file: ") + std::strerror(errno),
                error);
  }
  if (!S_ISREG(st.st_mode)) return fail(KeyFileStatus::kNotRegular, path, "the key file is not a regular file", error);
  if ((st.st_mode & 077) != 0) {
    char mode[8];
    std::snprintf(mode, sizeof mode, "%04o", static_cast<unsigned>(st.st_mode & 07777));
    return fail(KeyFileStatus::kBadPermissions, path,
                std::string("the key file is accessible by group or others (mode ") + mode + "); chmod 600 it", error);
  }
  const auto size = static_cast<long long>(st.st_size);
  if (size != static_cast<long long>(kKeyBytes) && size != static_cast<long long>(kHexDigits) &&
      size != static_cast<long long>(kMaxFileBytes)) {
    return fail(KeyFileStatus::kWrongSize, path,
                "the key file has " + std::to_string(size) + " bytes: expected 32 raw bytes or 64 hex digits", error);
  }

  unsigned char buffer[kMaxFileBytes + 1];  // one more, to see a file that grew since fstat
  std::size_t got = 0;
  while (got < sizeof buffer) {
    const ssize_t n = ::read(file.fd, buffer + got, sizeof buffer - got);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int e = errno;
      sodium_memzero(buffer, sizeof buffer);
      return fail(KeyFileStatus::kUnreadable, path, std::string("cannot read the key file: ") + std::strerror(e),
                  error);
    }
    if (n == 0) break;
    got += static_cast<std::size_t>(n);
  }
  if (got != static_cast<std::size_t>(size)) {
    sodium_memzero(buffer, sizeof buffer);
    return fail(KeyFileStatus::kWrongSize, path, "the key file changed size while it was read", error);
  }

  unsigned char bytes[kKeyBytes];
  KeyFileStatus status = KeyFileStatus::kOk;
  if (got == kKeyBytes) {
    std::memcpy(bytes, buffer, kKeyBytes);
  } else if (got == kMaxFileBytes && buffer[kHexDigits] != '\n') {
    status = KeyFileStatus::kBadContent;
  } else {
    std::size_t decoded = 0;
    const char* end = nullptr;
    if (sodium_hex2bin(bytes, sizeof bytes, reinterpret_cast<const char*>(buffer), kHexDigits, nullptr, &decoded,
                       &end) != 0 ||
        decoded != kKeyBytes || end != reinterpret_cast<const char*>(buffer) + kHexDigits) {
      status = KeyFileStatus::kBadContent;
    }
  }
  sodium_memzero(buffer, sizeof buffer);
  if (status != KeyFileStatus::kOk) {
    sodium_memzero(bytes, sizeof bytes);
    return fail(status, path, "the key file is not 64 hex digits (or 32 raw bytes)", error);
  }
  key.set(bytes);
  sodium_memzero(bytes, sizeof bytes);
  return KeyFileStatus::kOk;
}

}  // namespace usv::link
