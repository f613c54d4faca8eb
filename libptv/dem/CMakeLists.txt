# Embedded 2D DEM of the paper's silo (core + Eigen only; no io/analysis; what
# a finished run gives its user is the module above, libptv/dem_summary).
add_library(ptv_dem
  src/world.cpp
  src/integrator.cpp
  src/contact_batch.cpp
  src/verlet_kernels.cpp
  src/collision.cpp
  src/scene.cpp
  src/silo.cpp
  src/recorder.cpp
  src/run.cpp
)
add_library(ptv::dem ALIAS ptv_dem)
target_include_directories(ptv_dem PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(ptv_dem PUBLIC ptv::core PRIVATE ptv_warnings)
# sqrt never needs errno here (its arguments are >= 0): the plain instruction,
# without a check and library call beside it in the pair loop. GCC's SLP
# vectoriser packs the pair loop's x/y pairs into vectors at a cost in
# shuffles and register spills that is larger than the gain (measured 9%
# slower). Neither flag changes a result bit. No fused multiply-add
# (-ffp-contract=off): the contact kernel's AVX-512 copy (src/contact_batch.cpp)
# could fuse, and its results must be those of the baseline x86-64 code, bit
# for bit (on baseline x86-64 there is no FMA, so nothing changes there).
target_compile_options(ptv_dem PRIVATE -fno-math-errno -fno-tree-slp-vectorize -ffp-contract=off)
# The contact kernel's loop vectorises only if the Coulomb cap's division and
# square root may be computed for every lane (used only where it slips): no
# floating-point traps (never enabled here); values are IEEE's either way.
set_source_files_properties(src/contact_batch.cpp PROPERTIES COMPILE_OPTIONS -fno-trapping-math)
# Threads of the force loop (IntegratorOptions::threads, ptv/core/thread_pool.hpp).
target_link_libraries(ptv_dem PRIVATE Threads::Threads)

