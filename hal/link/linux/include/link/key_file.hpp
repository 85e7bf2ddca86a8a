#pragma once
/// Loading the fleet key from its file (Linux; docs/link.md, "Key file"). Start-up only: it
/// opens and reads a file and builds an error string.
#include <cstdint>
#include <string>

#include "link/fleet_key.hpp"

namespace usv::link {

enum class KeyFileStatus : std::uint8_t {
  kOk = 0,
  kUnreadable = 1,      ///< cannot be opened, stat'ed or read (missing, no permission, I/O error)
  kNotRegular = 2,      ///< a directory, device, FIFO, socket
  kBadPermissions = 3,  ///< readable or writable by group or others (st_mode & 077)
  kWrongSize = 4,       ///< neither 32 bytes nor 64 hex digits (with one optional trailing newline)
  kBadContent = 5,      ///< 64 characters that are not all hex digits
};

/// Reads the 32-byte fleet key from `path`: exactly 32 raw bytes, or 64 hexadecimal digits
/// optionally followed by one "\n" (65 bytes). The file must be a regular file with no
/// permission bit for group or others (chmod 600 or 400), checked on the opened file (fstat),
/// as OpenSSH does for private keys. On kOk `key` holds the key; on any other status `key` is
/// unchanged and `error` is one line naming the file (never any of its content). Every buffer
/// that held key material is wiped (sodium_memzero). Call init_crypto() first.
KeyFileStatus load_key_file(const std::string& path, FleetKey& key, std::string& error);

}  // namespace usv::link
