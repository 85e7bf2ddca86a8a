# Dense dual active-set QP solver: header-only templates, one header per part (qp_kernels.hpp,
# hessian_factor.hpp, row_structure.hpp, working_set_factor.hpp, qp_solver.hpp; types in
# qp_types.hpp), plus the status names.
target_sources(usv_control PRIVATE qp_status.cpp)
