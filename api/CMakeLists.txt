# handeye_api: JSON documents (problem, result, TCP), validation with field paths, and (later)
# HTTP routing. The one document format shared by the CLI, the daemon, the store and exports.
file(GLOB_RECURSE HANDEYE_API_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
if(HANDEYE_API_SOURCES)
  add_library(handeye_api STATIC ${HANDEYE_API_SOURCES})
  target_include_directories(handeye_api PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(handeye_api PUBLIC handeye_core nlohmann_json::nlohmann_json
    PRIVATE handeye_warnings)
else()
  add_library(handeye_api INTERFACE)
  target_include_directories(handeye_api INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(handeye_api INTERFACE handeye_core nlohmann_json::nlohmann_json)
endif()
