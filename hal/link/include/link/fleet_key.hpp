#pragma once
/// The fleet's shared key and the datagram tag (docs/link.md, "Authentication"). All
/// cryptography is libsodium's: HMAC-SHA-512-256 (crypto_auth_hmacsha512256), truncated to
/// kTagBytes, compared in constant time (sodium_memcmp); keys wiped with sodium_memzero.
#include <array>
#include <cstddef>
#include <cstdint>

#include "link/datagram.hpp"

namespace usv::link {

/// Bytes of the fleet key (crypto_auth_hmacsha512256_KEYBYTES).
inline constexpr std::size_t kKeyBytes = 32;

enum class CryptoStatus : std::uint8_t {
  kOk = 0,
  kInitFailed = 1,  ///< sodium_init() failed: the program must not use the link
};

/// Initialises libsodium (sodium_init). Programs call it once at start-up, before any sender,
/// receiver or key file; calling it again is harmless. Not in the hot path.
CryptoStatus init_crypto();

/// The 32-byte fleet key. Owns its bytes, wipes them (sodium_memzero) when destroyed or on
/// wipe(); never copied or moved, so that no stray copy of the key is left behind. Senders and
/// receivers keep a reference to it: it must outlive them.
class FleetKey {
 public:
  /// All-zero, not loaded.
  FleetKey() = default;
  /// Copies kKeyBytes bytes from `bytes`.
  explicit FleetKey(const std::uint8_t* bytes);
  ~FleetKey();
  FleetKey(const FleetKey&) = delete;
  FleetKey& operator=(const FleetKey&) = delete;
  FleetKey(FleetKey&&) = delete;
  FleetKey& operator=(FleetKey&&) = delete;

  /// Replaces the key with kKeyBytes bytes from `bytes`; loaded() becomes true.
  void set(const std::uint8_t* bytes);
  /// Zeroes the key; loaded() becomes false.
  void wipe();
  /// True once a key was set (the constructor with bytes, set(), or load_key_file).
  bool loaded() const { return loaded_; }
  /// The key's bytes (kKeyBytes). Never print or log them.
  const std::uint8_t* bytes() const { return bytes_.data(); }

 private:
  std::array<std::uint8_t, kKeyBytes> bytes_{};
  bool loaded_ = false;
};

/// tag = the first kTagBytes bytes of HMAC-SHA-512-256(key, data[0, length)). No heap.
void compute_tag(const FleetKey& key, const std::uint8_t* data, std::size_t length, std::uint8_t* tag);

/// True when `tag` (kTagBytes) is the tag of data[0, length) under `key`; constant-time
/// comparison (sodium_memcmp). No heap.
bool tag_matches(const FleetKey& key, const std::uint8_t* data, std::size_t length, const std::uint8_t* tag);

}  // namespace usv::link
