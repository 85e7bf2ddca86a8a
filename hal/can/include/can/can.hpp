#pragma once
// Everything of the NMEA 2000 codec in one include.
#include "can/codec.hpp"
#include "can/codec_status.hpp"
#include "can/fast_packet.hpp"
#include "can/geodetic.hpp"
#include "can/identifier.hpp"
#include "can/pgn.hpp"
#include "can/reassembler.hpp"
