file(GLOB BENCH_KERNEL_SOURCES CONFIGURE_DEPENDS kernels/*.cpp)
if(BENCH_KERNEL_SOURCES)
  add_executable(bench_kernels ${BENCH_KERNEL_SOURCES})
  target_link_libraries(bench_kernels PRIVATE thinshell_kernels benchmark::benchmark_main)
endif()

# The Jacobian assembly against its kernels (PETSc main; meshes meshes/square.geo in-process).
add_executable(bench_assembly assembly/bench_assembly.cpp)
target_link_libraries(bench_assembly PRIVATE thinshell benchmark::benchmark)
target_compile_definitions(bench_assembly PRIVATE THINSHELL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
