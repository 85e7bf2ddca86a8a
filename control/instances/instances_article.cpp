// The article variant's controller, QihMpc<kArticleHorizon, kArticleHorizon>, and its QP,
// compiled once here with control/'s flags (no exceptions, no RTTI): qih_mpc.hpp and
// qp_solver.hpp declare them `extern template`, so no other translation unit compiles them.
// One horizon per file, as before in sim_host: a callee shared by two horizons in one unit is no
// longer "called once" for GCC's inliner (+1,400 instructions per MPC step), and the files
// compile in parallel. A new size belongs in a file here and in its header's extern list.
#include "controller/controller_settings.hpp"
#include "mpc/qih_mpc.hpp"
#include "qp/qp_solver.hpp"

namespace usv {

static_assert(ctl::kArticleHorizon == 7 && mpc::QihMpc<7, 7>::kDecision == 21,
              "the horizon changed: update the instances here and the extern templates of the headers");

template class qp::QpSolver<21, 21>;  // QihMpc<7, 7>; usv-qp on the base and fast sequences
template class mpc::QihMpc<7, 7>;

}  // namespace usv
