#pragma once
// Small valid documents written out by hand, the starting point of the error and fuzz tests.
#include "handeye/api/json_text.hpp"

namespace handeye::test {

inline api::Json sample_problem_json() {
  return api::Json::parse(R"({
    "units": {"length": "mm", "angle": "deg"},
    "rotation": "Rz*Ry*Rx",
    "touch_points": [
      {"index": 0, "base": [600.0, -100.0, 20.0]},
      {"index": 4, "base": [600.0, 100.0, 20.0]},
      {"index": 15, "base": [450.0, -100.0, 20.0]},
      {"index": 19, "base": [450.0, 100.0, 20.0]}
    ],
    "captures": [
      {"id": "c01", "pose": [500.0, 0.0, 400.0, 180.0, 0.0, 90.0],
       "points": [{"index": 0, "camera": [-100.0, -60.0, 380.0]},
                  {"index": 4, "camera": [100.0, -60.0, 380.0]},
                  {"index": 15, "camera": [-100.0, 90.0, 380.0]},
                  {"index": 19, "camera": [100.0, 90.0, 380.0]}]},
      {"id": "c02", "pose": [520.0, 10.0, 410.0, 175.0, 5.0, 88.0],
       "points": [{"index": 0, "camera": [-95.0, -62.0, 385.0]},
                  {"index": 4, "camera": [104.0, -57.0, 381.0]},
                  {"index": 15, "camera": [-98.0, 93.0, 379.0]}]},
      {"id": "c03", "pose": [480.0, -20.0, 390.0, -178.0, -4.0, 95.0],
       "points": [{"index": 0, "camera": [-103.0, -58.0, 377.0]},
                  {"index": 4, "camera": [97.0, -63.0, 383.0]},
                  {"index": 15, "camera": [-101.0, 88.0, 376.0]},
                  {"index": 19, "camera": [99.0, 91.0, 384.0]}]}
    ],
    "solver": {"method": "robust", "max_iterations": 50}
  })");
}

inline api::Json sample_tcp_json() {
  return api::Json::parse(R"({
    "units": {"length": "mm", "angle": "deg"},
    "rotation": "Rz*Ry*Rx",
    "poses": [
      {"id": "t1", "pose": [500.0, 0.0, 300.0, 180.0, 0.0, 0.0]},
      {"id": "t2", "pose": [510.0, 5.0, 298.0, 150.0, 10.0, 5.0]},
      {"id": "t3", "pose": [495.0, -8.0, 297.0, -160.0, -25.0, 30.0]},
      {"id": "t4", "pose": [503.0, 12.0, 299.0, 170.0, 30.0, -40.0]}
    ]
  })");
}

}  // namespace handeye::test
