# Hardware-in-the-loop on real SocketCAN inside a QEMU virtual machine (docs/hil.md), label hil.
# Release builds only: the VM emulates the CPU (TCG), so a sanitizer build would not keep real time,
# and one VM run per `./run.sh test` is enough. hil_vm_boot runs the VM (a 40 s formation run, a
# 60 s run on simulated rtk sensors and a 30 s run with the SocketCAN error checks); the four checks
# read its results and report SKIPPED when it was skipped (no qemu, no kernel package).
if(USV_SANITIZE OR CMAKE_CROSSCOMPILING)
  return()
endif()
find_package(Python3 COMPONENTS Interpreter REQUIRED)
set(hil_out ${CMAKE_BINARY_DIR}/hil)
set(hil_check ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_hil.py)
# The sensors run is longer than the main one: its check compares the MSSE over t >= 20 s with a
# 0.01 m tolerance, and under TCG 2 s blocks of the HIL - offline error scatter by about +-0.01 m,
# so 60 s (a 40 s window, 400 instants) halves the variance a 40 s run's 20 s left.
set(hil_sensors_duration_s 60)
math(EXPR hil_sensors_window_s "${hil_sensors_duration_s} - 20")
add_test(NAME hil_vm_boot COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_vm.sh $<TARGET_FILE_DIR:usv-sim> ${hil_out}
         ${hil_sensors_duration_s})
# hil_accel: the choice of accelerator and the hang watchdog of hil-vm.sh against a stand-in qemu
# whose KVM hangs (tests/hil/test_accel.sh, docs/hil.md "Accelerator").
add_test(NAME hil_accel COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test_accel.sh $<TARGET_FILE_DIR:usv-sim>
         ${hil_out}/accel ${hil_out}/work/kernel)
add_test(NAME hil_formation COMMAND ${hil_check} formation --results ${hil_out} --offline ${hil_out}/offline)
add_test(NAME hil_socketcan_errors COMMAND ${hil_check} errors --results ${hil_out})
# hil_sensors: the VM's sensors run (usv-sim hil --sensors rtk, every usv-fw on its estimator and
# the standard sensor set) against the offline rtk run of the same seed (docs/hil.md), over t >= 20 s.
add_test(NAME hil_sensors COMMAND ${hil_check} sensors --results ${hil_out} --offline ${hil_out}/offline-rtk
         --duration ${hil_sensors_duration_s} --window ${hil_sensors_window_s})
add_test(NAME hil_canboat COMMAND ${hil_check} canboat --results ${hil_out}
         --analyzer ${CMAKE_CURRENT_SOURCE_DIR}/node_modules/.bin/analyzerjs)
# The canboat check of our proprietary frames and 128006 on a log of our own encoder's frames
# (can_sample.cpp): the same Python check as hil_canboat, without the VM. Label hil: it needs the
# decoder, which ./run.sh installs before the hil tests.
add_executable(hil_can_sample can_sample.cpp)
target_link_libraries(hil_can_sample PRIVATE usv_can usv_warnings)
add_test(NAME hil_canboat_sample COMMAND ${hil_check} canboat-sample --sample $<TARGET_FILE:hil_can_sample>
         --analyzer ${CMAKE_CURRENT_SOURCE_DIR}/node_modules/.bin/analyzerjs)
set_tests_properties(hil_canboat_sample PROPERTIES LABELS hil TIMEOUT 120)
set_tests_properties(hil_vm_boot PROPERTIES LABELS hil TIMEOUT 400 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
set_tests_properties(hil_accel PROPERTIES LABELS hil TIMEOUT 300 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE
                     DEPENDS hil_vm_boot)
set_tests_properties(hil_formation hil_socketcan_errors hil_sensors hil_canboat PROPERTIES
                     LABELS hil TIMEOUT 300 SKIP_RETURN_CODE 77 DEPENDS hil_vm_boot)
