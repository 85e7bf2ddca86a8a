// NmpcFormation<kOursHorizon, kOursHorizon>, in its own file so the horizons compile in parallel.
#include "nmpc_formation_impl.hpp"

namespace usv::sim {
template class NmpcFormation<kOursHorizon, kOursHorizon>;
}  // namespace usv::sim
