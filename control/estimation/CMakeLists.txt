# The onboard estimator (docs/estimation.md): EKF on the 4-DOF model, delayed scalar fusion.
target_sources(usv_control PRIVATE measurement_model.cpp process_model.cpp estimator_health.cpp vessel_ekf.cpp consistency.cpp)
