# The `handeye` executable: CLI subcommands and the daemon (`handeye serve`: Boost.Beast HTTP,
# spdlog, SQLite store).
find_package(SQLite3 REQUIRED)
file(GLOB_RECURSE HANDEYE_SERVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_executable(handeye ${HANDEYE_SERVER_SOURCES})
target_include_directories(handeye PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(handeye PRIVATE handeye_api handeye_drivers handeye_core handeye_warnings
  Boost::headers spdlog::spdlog SQLite::SQLite3 Threads::Threads)
target_compile_definitions(handeye PRIVATE HANDEYE_VERSION="${PROJECT_VERSION}"
  BOOST_BEAST_USE_STD_STRING_VIEW)
