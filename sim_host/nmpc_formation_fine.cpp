// NmpcFormation<ctl::kFineHorizon, ctl::kFineControlHorizon>, in its own file so the horizons compile in parallel.
#include "nmpc_formation_impl.hpp"

namespace usv::sim {
template class NmpcFormation<ctl::kFineHorizon, ctl::kFineControlHorizon>;
}  // namespace usv::sim
