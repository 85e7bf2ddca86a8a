#pragma once
/// The sensor frames of a plant state: moved to firmware/src/plant_frames.hpp (used by
/// `usv-fw --bench-loop` too); the simulator keeps its names.
#include "plant_frames.hpp"

namespace usv::sim {

using fw::kMaxSensorFrames;
using fw::sensor_frames;
using fw::SensorFrames;
using fw::SensorSelection;

}  // namespace usv::sim
