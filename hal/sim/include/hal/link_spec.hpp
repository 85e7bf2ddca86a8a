#pragma once
/// The text form of a LinkImpairment, for the simulator's `--link SPEC` option (docs/link.md):
///   ideal
///   delay=0.1,jitter=0.02,loss=0.1,burst=5,dup=0.01,reorder=0.01,corrupt=0.001,blackout=20:25
/// Start-up code: it allocates (strings), never throws.
#include <optional>
#include <string>

#include "hal/link_impairment.hpp"

namespace usv::hal {

/// Comma-separated key=value items, each key at most once (blackout up to kMaxBlackouts times),
/// every key optional; spaces around items, keys and values are ignored. `ideal` alone is the
/// ideal link.
///   delay, jitter  one-way delay and its uniform +- jitter, s, [0, kMaxLinkDelayS]
///   loss           mean loss probability, [0, 1]; independent unless burst is given
///   burst          mean burst length in datagrams, [1, kMaxBurstLength]: loss then comes in
///                  Gilbert-Elliott bursts (gilbert_elliott_from(loss, burst)); needs loss
///   dup, reorder, corrupt   probabilities, [0, 1]
///   blackout       START:END in s on the network clock, 0 <= START < END <= kMaxBlackoutTimeS
/// nullopt and a one-line printable `error` naming the key and value on anything else.
std::optional<LinkImpairment> parse_link_spec(const std::string& spec, std::string& error);

}  // namespace usv::hal
