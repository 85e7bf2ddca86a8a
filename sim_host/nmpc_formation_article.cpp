// NmpcFormation<kArticleHorizon, kArticleHorizon>, in its own file so the horizons compile in parallel.
#include "nmpc_formation_impl.hpp"

namespace usv::sim {
template class NmpcFormation<kArticleHorizon, kArticleHorizon>;
}  // namespace usv::sim
