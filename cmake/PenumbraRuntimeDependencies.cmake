# What the runtime a game links needs: GLM, threads (the shared job pool), libepoxy for GL and EGL
# for the headless context. Every one a Debian 12 package (third_party_notes/).
find_package(glm REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
