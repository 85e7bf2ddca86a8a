# Dense dual active-set QP solver: header-only templates (qp_solver.hpp, qp_types.hpp) plus the
# status names and explicit instantiations of the MPC sizes.
target_sources(usv_control PRIVATE qp_status.cpp)
