// libsodium behind the fleet key and the datagram tag: nothing else in the project calls it.
#include "link/fleet_key.hpp"

#include <sodium.h>

#include <array>

namespace usv::link {

static_assert(kKeyBytes == crypto_auth_hmacsha512256_KEYBYTES, "the fleet key is an HMAC-SHA-512-256 key");
static_assert(kTagBytes >= 16 && kTagBytes <= crypto_auth_hmacsha512256_BYTES, "tag: 16 bytes at least, truncated");

CryptoStatus init_crypto() { return sodium_init() < 0 ? CryptoStatus::kInitFailed : CryptoStatus::kOk; }

FleetKey::FleetKey(const std::uint8_t* bytes) { set(bytes); }

FleetKey::~FleetKey() { wipe(); }

void FleetKey::set(const std::uint8_t* bytes) {
  for (std::size_t i = 0; i < kKeyBytes; ++i) bytes_[i] = bytes[i];
  loaded_ = true;
}

void FleetKey::wipe() {
  sodium_memzero(bytes_.data(), bytes_.size());
  loaded_ = false;
}

void compute_tag(const FleetKey& key, const std::uint8_t* data, std::size_t length, std::uint8_t* tag) {
  std::array<unsigned char, crypto_auth_hmacsha512256_BYTES> full{};
  crypto_auth_hmacsha512256(full.data(), data, length, key.bytes());
  for (std::size_t i = 0; i < kTagBytes; ++i) tag[i] = full[i];
  sodium_memzero(full.data(), full.size());
}

bool tag_matches(const FleetKey& key, const std::uint8_t* data, std::size_t length, const std::uint8_t* tag) {
  std::array<unsigned char, crypto_auth_hmacsha512256_BYTES> full{};
  crypto_auth_hmacsha512256(full.data(), data, length, key.bytes());
  const bool same = sodium_memcmp(full.data(), tag, kTagBytes) == 0;
  sodium_memzero(full.data(), full.size());
  return same;
}

}  // namespace usv::link
