# All third-party packages, found once. Every one comes from Debian 12 (scripts/install-deps.sh).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
# dnn: the optional ONNX peach detector (docs/localization.md).
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs calib3d dnn)
find_package(Ceres 2 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(spdlog REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(Threads REQUIRED)

# Debian 12's VTK config (pulled in by PCL's) asks for MPI::MPI_C; we link no VTK, so an empty
# target satisfies it without dragging MPI in.
if(NOT TARGET MPI::MPI_C)
  add_library(MPI::MPI_C INTERFACE IMPORTED)
endif()
# filters, segmentation, sample_consensus, kdtree, search: peach segmentation and sphere fitting.
find_package(PCL 1.13 REQUIRED COMPONENTS common registration filters segmentation sample_consensus
  kdtree search)
# Link PCL per component target (pcl_common, pcl_registration, ...), never ${PCL_LIBRARIES}: that
# list carries VTK and Qt, which the daemon must not link.
