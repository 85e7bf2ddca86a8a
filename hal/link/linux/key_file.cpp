// The fleet key file: open, fstat (regular file, mode & 077 == 0, size), read, wipe.
#include "link/key_file.hpp"

#include <fcntl.h>
#include <sodium.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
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
      constexpr std::array<char, 16> kHex = {'0', '1', '2', '3', '4', '5', '6', '7',
                                             '8', '9', 'A', 'B', 'C', 'D', 'E', 'F'};
      out += "\\x";
      out += kHex[c >> 4];
      out += kHex[c & 0x0Fu];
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
  explicit Fd(int descriptor) : fd(descriptor) {}
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  Fd(Fd&&) = delete;
  Fd& operator=(Fd&&) = delete;
  int fd;
};

}  // namespace

KeyFileStatus load_key_file(const std::string& path, FleetKey& key, std::string& error) {
  // O_NONBLOCK: opening a FIFO must not wait for a writer (it is refused as not regular below).
  const Fd file(::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOCTTY | O_NONBLOCK));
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
    std::array<char, 8> mode{};
    (void)std::snprintf(mode.data(), mode.size(), "%04o", static_cast<unsigned>(st.st_mode & 07777));
    return fail(KeyFileStatus::kBadPermissions, path,
                std::string("the key file is accessible by group or others (mode ") + mode.data() + "); chmod 600 it",
                error);
  }
  const auto size = static_cast<long long>(st.st_size);
  if (size != static_cast<long long>(kKeyBytes) && size != static_cast<long long>(kHexDigits) &&
      size != static_cast<long long>(kMaxFileBytes)) {
    return fail(KeyFileStatus::kWrongSize, path,
                "the key file has " + std::to_string(size) + " bytes: expected 32 raw bytes or 64 hex digits", error);
  }

  std::array<char, kMaxFileBytes + 1> buffer{};  // one more, to see a file that grew since fstat
  std::size_t got = 0;
  while (got < buffer.size()) {
    const ssize_t n = ::read(file.fd, buffer.data() + got, buffer.size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int e = errno;
      sodium_memzero(buffer.data(), buffer.size());
      return fail(KeyFileStatus::kUnreadable, path, std::string("cannot read the key file: ") + std::strerror(e),
                  error);
    }
    if (n == 0) break;
    got += static_cast<std::size_t>(n);
  }
  if (got != static_cast<std::size_t>(size)) {
    sodium_memzero(buffer.data(), buffer.size());
    return fail(KeyFileStatus::kWrongSize, path, "the key file changed size while it was read", error);
  }

  std::array<std::uint8_t, kKeyBytes> bytes{};
  KeyFileStatus status = KeyFileStatus::kOk;
  if (got == kKeyBytes) {
    std::memcpy(bytes.data(), buffer.data(), kKeyBytes);
  } else if (got == kMaxFileBytes && buffer[kHexDigits] != '\n') {
    status = KeyFileStatus::kBadContent;
  } else {
    std::size_t decoded = 0;
    const char* end = nullptr;
    if (sodium_hex2bin(bytes.data(), bytes.size(), buffer.data(), kHexDigits, nullptr, &decoded, &end) != 0 ||
        decoded != kKeyBytes || end != buffer.data() + kHexDigits) {
      status = KeyFileStatus::kBadContent;
    }
  }
  sodium_memzero(buffer.data(), buffer.size());
  if (status != KeyFileStatus::kOk) {
    sodium_memzero(bytes.data(), bytes.size());
    return fail(status, path, "the key file is not 64 hex digits (or 32 raw bytes)", error);
  }
  key.set(bytes.data());
  sodium_memzero(bytes.data(), bytes.size());
  return KeyFileStatus::kOk;
}

}  // namespace usv::link
