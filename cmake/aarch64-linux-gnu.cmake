# Cross build for 64-bit Arm Linux with Debian's cross compiler and Debian's
# arm64 packages installed beside the native ones (multiarch): used by
# scripts/conformance-aarch64.sh, which runs the result under qemu-user.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)
# Libraries and their CMake packages from the arm64 folders only; headers and
# header-only packages (Eigen, CLI11, nlohmann-json) are shared by every architecture.
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_CROSSCOMPILING_EMULATOR qemu-aarch64 -L /usr/aarch64-linux-gnu)
