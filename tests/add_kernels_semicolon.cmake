# ctest add_kernels_semicolon: dhgen_add_kernels refuses a model path with ';' by name (CMake
# would split it into two arguments of dhgen; #24 item 12). Run as cmake -DROOT=<source> -P.
include(${ROOT}/cmake/dhgen_add_kernels.cmake)
dhgen_add_kernels(kernels MODEL "${ROOT}/robots/arms;more/planar2r.yaml")
