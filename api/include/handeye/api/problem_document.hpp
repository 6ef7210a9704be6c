#pragma once
// The problem document (docs/documents.md): units and rotation convention (both required), the
// touch points in the base frame, the captures (robot pose + circle centres in the camera
// frame), and optional solver options. Validation names every bad field by its JSON path.
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "handeye/api/document_error.hpp"
#include "handeye/api/json_text.hpp"
#include "handeye/core/hand_eye_problem.hpp"
#include "handeye/core/solver_options.hpp"

namespace handeye::api {

struct ProblemDocument {
  HandEyeProblem problem;
  SolverOptions options;    // the "solver" object; documented defaults where absent
  std::string description;  // optional free text
  // Optional "truth" object (ground truth written by `handeye example-problem`): kept verbatim,
  // never read by the solver. Null when absent.
  Json truth;
};

Parsed<ProblemDocument> parse_problem_document(const Json& document);
// JSON text -> document: syntax errors and repeated keys first, then the fields.
Parsed<ProblemDocument> parse_problem_document_text(std::string_view text);

// The same reading, saying also what kind of error it found and how it read the text.
struct ProblemText {
  Parsed<ProblemDocument> document;
  // The errors are the text's (not JSON, a key repeated in one object: a malformed request),
  // not the fields'.
  bool malformed = false;
  // Read straight from the text without building a JSON tree (the fast path for the common
  // case: plain ASCII strings without escapes, numbers in range); otherwise read via the tree.
  // Both give the same document and errors: the fields are read by one template.
  bool without_tree = false;
};
ProblemText read_problem_document_text(std::string_view text);

// Writes every field, the solver options in full, so parsing the output gives the input back.
Json problem_document_to_json(const ProblemDocument& document);

// One element of a capture's "points" as the document holds it: index, camera and, when known,
// the covariance (nine numbers, row-major). `length_scale` multiplies the lengths (and the
// covariance by its square): the daemon's captures come in millimetres and are stored in their
// calibration's unit.
Json capture_point_to_json(const CapturePoint& point, double length_scale = 1.0);

}  // namespace handeye::api
