# 32-bit ARM Linux with hard float (ARMv7-A, VFPv3-D16, Debian armhf), Debian's
# g++-arm-linux-gnueabihf. Tests run under qemu-arm (Debian qemu-user). Preset: armhf (docs/cross.md).
set(USV_CROSS_TRIPLE arm-linux-gnueabihf)
set(USV_CROSS_PROCESSOR arm)
set(USV_CROSS_QEMU qemu-arm)
# GCC 12 for 32-bit ARM reports a false -Waggressive-loop-optimizations in the scalar tail of
# control/qp/qp_solver.hpp's all_finite() once inlined with a constant size (the tail loop is
# dead there; on 32 bits GCC bounds it by the address space, "iteration 536870911 invokes
# undefined behavior"). It stays a warning here instead of an error (docs/cross.md).
set(USV_CROSS_EXTRA_FLAGS "-Wno-error=aggressive-loop-optimizations")
include(${CMAKE_CURRENT_LIST_DIR}/linux-gnu-cross.cmake)
