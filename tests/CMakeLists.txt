find_package(Catch2 REQUIRED)
include(Catch)

# One Catch2 main compiled once, shared by every suite.
add_library(handeye_catch_main STATIC catch_main.cpp)
target_link_libraries(handeye_catch_main PUBLIC Catch2::Catch2)

# handeye_add_suite(NAME DIR LIBS...): every .cpp under DIR is one suite executable; each
# TEST_CASE becomes its own ctest test. Suites with no sources yet are skipped.
function(handeye_add_suite name dir)
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(${name} ${sources})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE handeye_catch_main handeye_warnings ${ARGN})
  target_compile_definitions(${name} PRIVATE
    HANDEYE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    HANDEYE_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared"
    HANDEYE_BINARY_DIR="${PROJECT_BINARY_DIR}")
  catch_discover_tests(${name} TEST_PREFIX "${dir}: " PROPERTIES SKIP_RETURN_CODE 4)
endfunction()

handeye_add_suite(handeye_core_tests core handeye_core)
handeye_add_suite(handeye_api_tests api handeye_api handeye_core)
handeye_add_suite(handeye_drivers_tests drivers handeye_drivers handeye_core)
handeye_add_suite(handeye_vision_tests vision handeye_api handeye_drivers handeye_core)
handeye_add_suite(handeye_server_tests server handeye_api handeye_drivers handeye_core)
