find_package(benchmark REQUIRED)
# Every bench/bench_*.cpp is one Google Benchmark binary.
file(GLOB HANDEYE_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${HANDEYE_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE handeye_core handeye_drivers handeye_api benchmark::benchmark
    pcl_common pcl_registration handeye_warnings)
endforeach()
# The PCL peer (TransformationEstimationSVD) instantiates Eigen's SSE float loads, which GCC 12
# flags with -Warray-bounds inside xmmintrin.h (a false positive in PCL/Eigen code, not ours).
if(TARGET bench_solver AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_compile_options(bench_solver PRIVATE -Wno-array-bounds)
endif()
