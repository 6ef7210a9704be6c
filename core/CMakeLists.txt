# handeye_core: pure computation. Links Eigen, OpenCV, PCL and Ceres at most; never drivers,
# HTTP, the store or logging sinks.
file(GLOB_RECURSE HANDEYE_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(handeye_core STATIC ${HANDEYE_CORE_SOURCES})
target_include_directories(handeye_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(handeye_core SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(handeye_core
  PUBLIC Eigen3::Eigen ${OpenCV_LIBS}
  PRIVATE Ceres::ceres handeye_warnings
  # PCL per component, never ${PCL_LIBRARIES} (VTK/Qt); used by the peach segmentation only.
  pcl_common pcl_filters pcl_segmentation pcl_sample_consensus pcl_kdtree pcl_search)
