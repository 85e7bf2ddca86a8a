# 64-bit ARM Linux (e.g. a Cortex-A53/A72 vessel computer), Debian's g++-aarch64-linux-gnu.
# Tests run under qemu-aarch64 (Debian qemu-user). Preset: aarch64 (docs/cross.md).
set(USV_CROSS_TRIPLE aarch64-linux-gnu)
set(USV_CROSS_PROCESSOR aarch64)
set(USV_CROSS_QEMU qemu-aarch64)
include(${CMAKE_CURRENT_LIST_DIR}/linux-gnu-cross.cmake)
