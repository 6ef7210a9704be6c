find_package(benchmark REQUIRED)
# Every bench/bench_*.cpp is one Google Benchmark binary.
file(GLOB HANDEYE_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${HANDEYE_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE handeye_core handeye_drivers handeye_api benchmark::benchmark
    pcl_common pcl_registration handeye_warnings)
endforeach()
