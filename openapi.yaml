openapi: 3.1.0
info:
  title: handeye daemon API
  version: 0.1.0
  summary: Eye-in-hand TOF camera calibration (Zhang et al., Front. Plant Sci. 2023) and peach localization.
  description: |
    JSON over HTTP/1.1 under /v1. Errors are RFC 9457 `application/problem+json` documents with
    `status`, `code`, `detail`, the offending `field` (a JSON path into the request body, or a
    parameter/header name) and a `hint` saying how to fix it. Problem and result documents are
    those of docs/documents.md. When a token is configured, every POST/PUT/DELETE that changes
    stored state needs
    `Authorization: Bearer <token>`. Every response carries `X-Request-Id` (echoed when sent).
    The `/v1/sim/` paths exist only when the daemon runs the simulated devices.
servers:
  - url: http://127.0.0.1:8080
security:
  - {}
  - bearer: []
tags:
  - {name: system, description: 'Health, readiness, version, the route list and the audit trail.'}
  - {name: devices, description: 'Camera and robot: status, connect, pose, move, stop, capture.'}
  - {name: calibrations, description: 'Calibration resources: captures, touch points, the capture run.'}
  - {name: solve, description: 'Solving problem documents, results, activation, the TCP calibration.'}
  - {name: localization, description: 'Peach localization with the active calibration.'}
  - {name: jobs, description: 'Long-running work: progress, server-sent events, cancellation.'}
  - {name: board, description: 'The calibration board as SVG, PDF or PNG.'}
  - {name: sim, description: 'Simulator only: ground truth, touch emulation, fault injection.'}
paths:
  /v1/health:
    get:
      tags: [system]
      summary: Liveness
      operationId: health
      security: []
      responses:
        '200': {description: The process answers., content: {application/json: {schema: {$ref: '#/components/schemas/Status'}}}}
  /v1/ready:
    get:
      tags: [system]
      summary: Readiness (store open, listening, not shutting down)
      operationId: ready
      security: []
      responses:
        '200': {description: Ready., content: {application/json: {schema: {type: object}}}}
        '503': {$ref: '#/components/responses/Unavailable'}
  /v1/version:
    get:
      tags: [system]
      summary: Version, API level, store schema version
      operationId: version
      security: []
      responses:
        '200': {description: Version., content: {application/json: {schema: {$ref: '#/components/schemas/Version'}}}}
  /v1/routes:
    get:
      tags: [system]
      summary: The route table the server serves
      operationId: routes
      security: []
      responses:
        '200': {description: Routes., content: {application/json: {schema: {type: object, properties: {routes: {type: array, items: {type: object}}}}}}}
  /v1/audit:
    get:
      tags: [system]
      summary: Audit trail of mutating requests (newest first)
      operationId: audit
      parameters:
        - {name: limit, in: query, schema: {type: integer, minimum: 1, maximum: 10000, default: 100}}
      responses:
        '200': {description: Entries., content: {application/json: {schema: {type: object, properties: {entries: {type: array, items: {$ref: '#/components/schemas/AuditEntry'}}}}}}}
        '400': {$ref: '#/components/responses/BadRequest'}
  /v1/devices:
    get:
      tags: [devices]
      summary: Camera and robot status (model, serial, connected, sim or real) and who holds them
      operationId: devices
      responses:
        '200': {description: Status., content: {application/json: {schema: {$ref: '#/components/schemas/DeviceStatus'}}}}
        '504': {$ref: '#/components/responses/DeviceTimeout'}
  /v1/devices/{device}/connect:
    post:
      tags: [devices]
      summary: Open the camera / connect and enable the robot
      operationId: connectDevice
      parameters: [{$ref: '#/components/parameters/Device'}]
      responses:
        '200': {description: The device's status., content: {application/json: {schema: {type: object}}}}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '404': {$ref: '#/components/responses/NotFound'}
        '409': {$ref: '#/components/responses/Conflict'}
        '502': {$ref: '#/components/responses/DeviceFault'}
        '504': {$ref: '#/components/responses/DeviceTimeout'}
  /v1/devices/{device}/disconnect:
    post:
      tags: [devices]
      summary: Close the camera / disconnect the robot (stops motion first)
      operationId: disconnectDevice
      parameters: [{$ref: '#/components/parameters/Device'}]
      responses:
        '200': {description: The device's status., content: {application/json: {schema: {type: object}}}}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '404': {$ref: '#/components/responses/NotFound'}
        '409': {$ref: '#/components/responses/Conflict'}
        '504': {$ref: '#/components/responses/DeviceTimeout'}
  /v1/robot/pose:
    get:
      tags: [devices]
      summary: The robot's end (flange) and TCP pose in its own format
      operationId: robotPose
      responses:
        '200': {description: Poses., content: {application/json: {schema: {type: object, properties: {end_pose: {$ref: '#/components/schemas/PoseDocument'}, tcp_pose: {$ref: '#/components/schemas/PoseDocument'}}}}}}
        '503': {$ref: '#/components/responses/Unavailable'}
        '504': {$ref: '#/components/responses/DeviceTimeout'}
  /v1/robot/move:
    post:
      tags: [devices]
      summary: Move the flange to a pose (blocks until there; bounded by devices.timeout_ms)
      operationId: robotMove
      requestBody:
        required: true
        content: {application/json: {schema: {$ref: '#/components/schemas/MoveRequest'}}}
      responses:
        '200': {description: Arrived., content: {application/json: {schema: {type: object}}}}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '409': {$ref: '#/components/responses/Conflict'}
        '422': {$ref: '#/components/responses/Unprocessable'}
        '503': {$ref: '#/components/responses/Unavailable'}
        '504': {$ref: '#/components/responses/DeviceTimeout'}
  /v1/robot/stop:
    post:
      tags: [devices]
      summary: Halt any motion at once (works while a job holds the robot)
      operationId: robotStop
      responses:
        '200': {description: Stopped., content: {application/json: {schema: {type: object}}}}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
  /v1/camera/capture:
    post:
      tags: [devices]
      summary: Capture one frame and detect the board; frames downloadable
      operationId: cameraCapture
      requestBody:
        required: false
        content: {application/json: {schema: {type: object, additionalProperties: false, properties: {calibration_id: {type: string, description: whose board spec to detect}}}}}
      responses:
        '201': {description: The frame and its detection., content: {application/json: {schema: {$ref: '#/components/schemas/Snapshot'}}}}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '404': {$ref: '#/components/responses/NotFound'}
        '409': {$ref: '#/components/responses/Conflict'}
        '502': {$ref: '#/components/responses/DeviceFault'}
        '504': {$ref: '#/components/responses/DeviceTimeout'}
  /v1/camera/frames/{frame_id}/{file}:
    get:
      tags: [devices]
      summary: A file of a captured frame (intensity.png, depth.png 16-bit mm, color.png, overlay.png)
      operationId: cameraFrameFile
      parameters:
        - {name: frame_id, in: path, required: true, schema: {type: string}}
        - {$ref: '#/components/parameters/FrameFile'}
      responses:
        '200': {description: PNG., content: {image/png: {schema: {type: string, format: binary}}}}
        '404': {$ref: '#/components/responses/NotFound'}
  /v1/calibrations:
    post:
      tags: [calibrations]
      summary: Create a calibration (pose format, board, solver options, taught poses)
      operationId: createCalibration
      requestBody:
        required: true
        content: {application/json: {schema: {$ref: '#/components/schemas/CalibrationCreate'}}}
      responses:
        '201': {description: Created., headers: {Location: {schema: {type: string}}}, content: {application/json: {schema: {$ref: '#/components/schemas/Calibration'}}}}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '413': {$ref: '#/components/responses/TooLarge'}
        '415': {$ref: '#/components/responses/UnsupportedMediaType'}
        '422': {$ref: '#/components/responses/Unprocessable'}
    get:
      tags: [calibrations]
      summary: List calibrations
      operationId: listCalibrations
      responses:
        '200': {description: All calibrations., content: {application/json: {schema: {type: object, properties: {calibrations: {type: array, items: {$ref: '#/components/schemas/Calibration'}}}}}}}
  /v1/calibrations/{id}:
    parameters: [{$ref: '#/components/parameters/CalibrationId'}]
    get:
      tags: [calibrations]
      summary: One calibration with counts, results and whether it is active
      operationId: getCalibration
      responses:
        '200': {description: The calibration., content: {application/json: {schema: {$ref: '#/components/schemas/Calibration'}}}}
        '404': {$ref: '#/components/responses/NotFound'}
    delete:
      tags: [calibrations]
      summary: Delete a calibration with its captures, frames, touch points and results
      operationId: deleteCalibration
      responses:
        '204': {description: Deleted.}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '404': {$ref: '#/components/responses/NotFound'}
        '409': {$ref: '#/components/responses/Conflict'}
  /v1/calibrations/{id}/start:
    parameters: [{$ref: '#/components/parameters/CalibrationId'}]
    post:
      tags: [calibrations, jobs]
      summary: Start calibration - move through the taught poses, capture and detect at each (a job)
      operationId: startCalibration
      responses:
        '202': {description: 'The job, at once.', headers: {Location: {schema: {type: string}}}, content: {application/json: {schema: {$ref: '#/components/schemas/Job'}}}}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '404': {$ref: '#/components/responses/NotFound'}
        '409': {$ref: '#/components/responses/Conflict'}
        '422': {$ref: '#/components/responses/Unprocessable'}
  /v1/calibrations/{id}/captures:
    parameters: [{$ref: '#/components/parameters/CalibrationId'}]
    post:
      tags: [calibrations]
      summary: Host-driven capture now, with the robot pose in the body
      operationId: addCapture
      requestBody:
        required: true
        content: {application/json: {schema: {type: object, required: [pose], additionalProperties: false, properties: {pose: {$ref: '#/components/schemas/Pose'}}}}}
      responses:
        '201': {description: Stored (committed and fsynced before this answer)., content: {application/json: {schema: {$ref: '#/components/schemas/Capture'}}}}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '404': {$ref: '#/components/responses/NotFound'}
        '409': {$ref: '#/components/responses/Conflict'}
        '422': {$ref: '#/components/responses/Unprocessable'}
        '502': {$ref: '#/components/responses/DeviceFault'}
        '504': {$ref: '#/components/responses/DeviceTimeout'}
    get:
      tags: [calibrations]
      summary: List captures in order
      operationId: listCaptures
      responses:
        '200': {description: Captures., content: {application/json: {schema: {type: object, properties: {captures: {type: array, items: {$ref: '#/components/schemas/Capture'}}}}}}}
        '404': {$ref: '#/components/responses/NotFound'}
  /v1/calibrations/{id}/captures/{capture_id}:
    parameters:
      - {$ref: '#/components/parameters/CalibrationId'}
      - {name: capture_id, in: path, required: true, schema: {type: string}}
    get:
      tags: [calibrations]
      summary: One capture
      operationId: getCapture
      responses:
        '200': {description: The capture., content: {application/json: {schema: {$ref: '#/components/schemas/Capture'}}}}
        '404': {$ref: '#/components/responses/NotFound'}
    delete:
      tags: [calibrations]
      summary: Drop a capture from the calibration
      operationId: deleteCapture
      responses:
        '204': {description: Deleted.}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '404': {$ref: '#/components/responses/NotFound'}
  /v1/calibrations/{id}/captures/{capture_id}/{file}:
    get:
      tags: [calibrations]
      summary: A frame file of a capture (replay format of the device layer)
      operationId: captureFile
      parameters:
        - {$ref: '#/components/parameters/CalibrationId'}
        - {name: capture_id, in: path, required: true, schema: {type: string}}
        - {$ref: '#/components/parameters/FrameFile'}
      responses:
        '200': {description: PNG., content: {image/png: {schema: {type: string, format: binary}}}}
        '404': {$ref: '#/components/responses/NotFound'}
  /v1/calibrations/{id}/touch-points:
    parameters: [{$ref: '#/components/parameters/CalibrationId'}]
    get:
      tags: [calibrations]
      summary: List touch points
      operationId: listTouchPoints
      responses:
        '200': {description: Touch points., content: {application/json: {schema: {type: object, properties: {touch_points: {type: array, items: {$ref: '#/components/schemas/TouchPoint'}}}}}}}
        '404': {$ref: '#/components/responses/NotFound'}
    post:
      tags: [calibrations]
      summary: Record a touch point by circle index or corner, from the robot's TCP or from coordinates
      operationId: addTouchPoint
      requestBody:
        required: true
        content: {application/json: {schema: {$ref: '#/components/schemas/TouchPointCreate'}}}
      responses:
        '201': {description: Stored (replaces that circle's earlier point)., content: {application/json: {schema: {$ref: '#/components/schemas/TouchPoint'}}}}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '404': {$ref: '#/components/responses/NotFound'}
        '422': {$ref: '#/components/responses/Unprocessable'}
        '503': {$ref: '#/components/responses/Unavailable'}
    put:
      tags: [calibrations]
      summary: Replace every touch point
      operationId: replaceTouchPoints
      requestBody:
        required: true
        content: {application/json: {schema: {type: object, required: [touch_points], additionalProperties: false, properties: {touch_points: {type: array, items: {$ref: '#/components/schemas/TouchPointCreate'}}}}}}
      responses:
        '200': {description: The new list., content: {application/json: {schema: {type: object}}}}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '404': {$ref: '#/components/responses/NotFound'}
        '422': {$ref: '#/components/responses/Unprocessable'}
  /v1/calibrations/{id}/touch-points/{index}:
    delete:
      tags: [calibrations]
      summary: Delete the touch point of one circle
      operationId: deleteTouchPoint
      parameters:
        - {$ref: '#/components/parameters/CalibrationId'}
        - {name: index, in: path, required: true, schema: {type: integer, minimum: 0}}
      responses:
        '204': {description: Deleted.}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '404': {$ref: '#/components/responses/NotFound'}
  /v1/calibrations/{id}/solve:
    parameters: [{$ref: '#/components/parameters/CalibrationId'}]
    post:
      tags: [solve]
      summary: Solve the stored problem with a method and options; the result is kept
      operationId: solveCalibration
      requestBody:
        required: false
        content: {application/json: {schema: {type: object, additionalProperties: false, properties: {method: {$ref: '#/components/schemas/SolverMethod'}, solver: {type: object, description: solver options of the problem document (merged over the calibration's)}}}}}
      responses:
        '201': {description: The result document., headers: {Location: {schema: {type: string}}, X-Result-Id: {schema: {type: string}}}, content: {application/json: {schema: {$ref: '#/components/schemas/ResultDocument'}}}}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '404': {$ref: '#/components/responses/NotFound'}
        '422': {$ref: '#/components/responses/Unprocessable'}
  /v1/calibrations/{id}/results:
    get:
      tags: [solve]
      summary: The results of every solve (to compare methods)
      operationId: listResults
      parameters: [{$ref: '#/components/parameters/CalibrationId'}]
      responses:
        '200': {description: Summaries., content: {application/json: {schema: {type: object, properties: {results: {type: array, items: {type: object}}}}}}}
        '404': {$ref: '#/components/responses/NotFound'}
  /v1/calibrations/{id}/results/{result_id}:
    get:
      tags: [solve]
      summary: One stored result document
      operationId: getResult
      parameters:
        - {$ref: '#/components/parameters/CalibrationId'}
        - {name: result_id, in: path, required: true, schema: {type: string}}
      responses:
        '200': {description: The result document., content: {application/json: {schema: {$ref: '#/components/schemas/ResultDocument'}}}}
        '404': {$ref: '#/components/responses/NotFound'}
  /v1/calibrations/{id}/activate:
    post:
      tags: [solve]
      summary: Make a result (default the latest successful) the hand-eye localization uses
      operationId: activate
      parameters: [{$ref: '#/components/parameters/CalibrationId'}]
      requestBody:
        required: false
        content: {application/json: {schema: {type: object, additionalProperties: false, properties: {result_id: {type: string}}}}}
      responses:
        '200': {description: The active calibration., content: {application/json: {schema: {$ref: '#/components/schemas/Active'}}}}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '404': {$ref: '#/components/responses/NotFound'}
        '422': {$ref: '#/components/responses/Unprocessable'}
  /v1/calibrations/{id}/problem:
    get:
      tags: [solve]
      summary: Export the stored data as a problem document
      operationId: exportProblem
      parameters: [{$ref: '#/components/parameters/CalibrationId'}]
      responses:
        '200': {description: The problem document., content: {application/json: {schema: {$ref: '#/components/schemas/ProblemDocument'}}}}
        '404': {$ref: '#/components/responses/NotFound'}
  /v1/active:
    get:
      tags: [solve]
      summary: The active calibration and its result document
      operationId: getActive
      responses:
        '200': {description: Active., content: {application/json: {schema: {$ref: '#/components/schemas/Active'}}}}
        '404': {$ref: '#/components/responses/NotFound'}
  /v1/solve:
    post:
      tags: [solve]
      summary: Stateless solve of a problem document
      operationId: solve
      security: []   # computes from the body, stores nothing: open and not audited
      requestBody:
        required: true
        content: {application/json: {schema: {$ref: '#/components/schemas/ProblemDocument'}}}
      responses:
        '200': {description: The result document., content: {application/json: {schema: {$ref: '#/components/schemas/ResultDocument'}}}}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '413': {$ref: '#/components/responses/TooLarge'}
        '415': {$ref: '#/components/responses/UnsupportedMediaType'}
        '422': {$ref: '#/components/responses/Unprocessable'}
  /v1/tcp:
    post:
      tags: [solve]
      summary: TCP four-point calibration of a TCP document
      operationId: solveTcp
      security: []   # computes from the body, stores nothing: open and not audited
      requestBody:
        required: true
        content: {application/json: {schema: {type: object, description: TCP document of docs/documents.md}}}
      responses:
        '200': {description: The TCP result document., content: {application/json: {schema: {type: object}}}}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '415': {$ref: '#/components/responses/UnsupportedMediaType'}
        '422': {$ref: '#/components/responses/Unprocessable'}
  /v1/localize:
    post:
      tags: [localization]
      summary: Locate the peaches in view (capture now, or a stored frame) in the camera, end and base frames
      description: |
        With an empty body the daemon reads the robot's end pose, captures a frame now and keeps
        it as a snapshot (`frame_id`, replay format with its pose). `{"frame_id"}` localizes a
        stored snapshot again; `{"calibration_id", "capture_id"}` a calibration capture. The
        centres are carried camera -> end with the active calibration and end -> base with the
        robot pose at capture, in the active calibration's units and rotation convention
        (docs/localization.md). Without an active calibration: 409 `no_active_calibration`.
      operationId: localize
      requestBody:
        required: false
        content: {application/json: {schema: {$ref: '#/components/schemas/LocalizeRequest'}}}
      responses:
        '200': {description: The localization document., content: {application/json: {schema: {$ref: '#/components/schemas/Localization'}}}}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '404': {$ref: '#/components/responses/NotFound'}
        '409': {$ref: '#/components/responses/Conflict'}
        '422': {$ref: '#/components/responses/Unprocessable'}
        '502': {$ref: '#/components/responses/DeviceFault'}
        '503': {$ref: '#/components/responses/Unavailable'}
        '504': {$ref: '#/components/responses/DeviceTimeout'}
  /v1/localizations/{id}/overlay.png:
    get:
      tags: [localization]
      summary: The colour image of a localization with each peach's box, id, fitted outline and flags
      operationId: localizationOverlay
      parameters:
        - {name: id, in: path, required: true, schema: {type: string}, example: loc_4b1e0c9d2a7f}
      responses:
        '200': {description: PNG., content: {image/png: {schema: {type: string, format: binary}}}}
        '404': {$ref: '#/components/responses/NotFound'}
  /v1/jobs:
    get:
      tags: [jobs]
      summary: Jobs of this run and of earlier runs (those a crash cut short are "interrupted")
      operationId: listJobs
      responses:
        '200': {description: Jobs., content: {application/json: {schema: {type: object, properties: {jobs: {type: array, items: {$ref: '#/components/schemas/Job'}}}}}}}
  /v1/jobs/{id}:
    get:
      tags: [jobs]
      summary: Job state and progress
      operationId: getJob
      parameters: [{$ref: '#/components/parameters/JobId'}]
      responses:
        '200': {description: The job., content: {application/json: {schema: {$ref: '#/components/schemas/Job'}}}}
        '404': {$ref: '#/components/responses/NotFound'}
  /v1/jobs/{id}/events:
    get:
      tags: [jobs]
      summary: Server-sent events of the job (every event from the start; ends with the job)
      operationId: jobEvents
      parameters: [{$ref: '#/components/parameters/JobId'}]
      responses:
        '200':
          description: 'text/event-stream: `event:` state | move | capture | capture_failed | progress | done; `data:` one JSON object.'
          content: {text/event-stream: {schema: {type: string}}}
        '404': {$ref: '#/components/responses/NotFound'}
  /v1/jobs/{id}/cancel:
    post:
      tags: [jobs]
      summary: Cancel the job and stop the robot; waits until the job has ended
      operationId: cancelJob
      parameters: [{$ref: '#/components/parameters/JobId'}]
      responses:
        '202': {description: The job after cancellation., content: {application/json: {schema: {$ref: '#/components/schemas/Job'}}}}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '404': {$ref: '#/components/responses/NotFound'}
        '409': {$ref: '#/components/responses/Conflict'}
  /v1/board.svg:
    get:
      tags: [board]
      summary: The printable board (true scale)
      operationId: boardSvg
      security: []
      parameters: [{$ref: '#/components/parameters/BoardCalibration'}]
      responses:
        '200': {description: SVG., content: {image/svg+xml: {schema: {type: string}}}}
        '404': {$ref: '#/components/responses/NotFound'}
        '422': {$ref: '#/components/responses/Unprocessable'}
  /v1/board.pdf:
    get:
      tags: [board]
      summary: The printable board as a one-page PDF
      operationId: boardPdf
      security: []
      parameters: [{$ref: '#/components/parameters/BoardCalibration'}]
      responses:
        '200': {description: PDF., content: {application/pdf: {schema: {type: string, format: binary}}}}
        '404': {$ref: '#/components/responses/NotFound'}
        '422': {$ref: '#/components/responses/Unprocessable'}
  /v1/board.png:
    get:
      tags: [board]
      summary: The board rasterized
      operationId: boardPng
      security: []
      parameters:
        - {$ref: '#/components/parameters/BoardCalibration'}
        - {name: dpi, in: query, schema: {type: number, minimum: 10, maximum: 1200, default: 150}}
      responses:
        '200': {description: PNG., content: {image/png: {schema: {type: string, format: binary}}}}
        '400': {$ref: '#/components/responses/BadRequest'}
        '404': {$ref: '#/components/responses/NotFound'}
        '422': {$ref: '#/components/responses/Unprocessable'}
  /v1/sim/truth:
    get:
      tags: [sim]
      summary: Simulator ground truth (camera_to_end, board placement, peaches, taught poses)
      operationId: simTruth
      responses:
        '200': {description: Truth., content: {application/json: {schema: {$ref: '#/components/schemas/SimTruth'}}}}
  /v1/sim/touch:
    post:
      tags: [sim]
      summary: Bring the simulated TCP onto board circle k (the operator jogging the arm)
      operationId: simTouch
      requestBody:
        required: true
        content: {application/json: {schema: {$ref: '#/components/schemas/CircleRef'}}}
      responses:
        '200': {description: What the touch recorded., content: {application/json: {schema: {type: object}}}}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '409': {$ref: '#/components/responses/Conflict'}
        '422': {$ref: '#/components/responses/Unprocessable'}
        '504': {$ref: '#/components/responses/DeviceTimeout'}
  /v1/sim/faults:
    post:
      tags: [sim]
      summary: Inject a fault (camera drop-out, robot timeout or disconnect)
      operationId: simFaults
      requestBody:
        required: true
        content:
          application/json:
            schema:
              type: object
              additionalProperties: false
              properties:
                camera: {type: string, enum: [fail_next]}
                robot: {type: string, enum: [stall_next_move, disconnect_during_next_move, disconnect_now]}
      responses:
        '200': {description: Injected., content: {application/json: {schema: {type: object}}}}
        '400': {$ref: '#/components/responses/BadRequest'}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '422': {$ref: '#/components/responses/Unprocessable'}
components:
  securitySchemes:
    bearer: {type: http, scheme: bearer, description: 'config `token` or HANDEYE_TOKEN; required on POST/PUT/DELETE when set'}
  parameters:
    CalibrationId: {name: id, in: path, required: true, schema: {type: string}, example: cal_3f2a9c01d4e5}
    JobId: {name: id, in: path, required: true, schema: {type: string}, example: job_0c1d2e3f4a5b}
    Device: {name: device, in: path, required: true, schema: {type: string, enum: [camera, robot]}}
    FrameFile: {name: file, in: path, required: true, schema: {type: string, enum: [intensity.png, depth.png, color.png, overlay.png]}}
    BoardCalibration: {name: calibration, in: query, required: false, schema: {type: string}, description: use this calibration's board spec (default the simulator's or the default board)}
  responses:
    BadRequest: {description: 'Malformed request (invalid JSON, wrong type, unknown field).', content: {application/problem+json: {schema: {$ref: '#/components/schemas/Problem'}}}}
    Unauthorized: {description: Missing bearer token., headers: {WWW-Authenticate: {schema: {type: string}}}, content: {application/problem+json: {schema: {$ref: '#/components/schemas/Problem'}}}}
    Forbidden: {description: Wrong bearer token., content: {application/problem+json: {schema: {$ref: '#/components/schemas/Problem'}}}}
    NotFound: {description: Unknown id or route., content: {application/problem+json: {schema: {$ref: '#/components/schemas/Problem'}}}}
    Conflict: {description: 'The devices are held by a job or request (the problem names it: `holder`, `job_id`), or the job already ended.', content: {application/problem+json: {schema: {$ref: '#/components/schemas/Problem'}}}}
    TooLarge: {description: Body over http.body_limit_bytes., content: {application/problem+json: {schema: {$ref: '#/components/schemas/Problem'}}}}
    UnsupportedMediaType: {description: Body is not JSON., content: {application/problem+json: {schema: {$ref: '#/components/schemas/Problem'}}}}
    Unprocessable: {description: 'Well-formed but invalid (NaN, wrong size, unknown method, not enough data to solve, board not found); `errors` lists every field.', content: {application/problem+json: {schema: {$ref: '#/components/schemas/Problem'}}}}
    Unavailable: {description: 'Not ready, or the device is not connected.', content: {application/problem+json: {schema: {$ref: '#/components/schemas/Problem'}}}}
    DeviceFault: {description: The device reported a failure., content: {application/problem+json: {schema: {$ref: '#/components/schemas/Problem'}}}}
    DeviceTimeout: {description: The device did not answer within devices.timeout_ms., content: {application/problem+json: {schema: {$ref: '#/components/schemas/Problem'}}}}
  schemas:
    Problem:
      type: object
      required: [type, title, status, code, detail]
      properties:
        type: {type: string}
        title: {type: string}
        status: {type: integer}
        code: {type: string, examples: [invalid_json, missing_field, device_busy, not_enough_data]}
        detail: {type: string}
        field: {type: string, description: 'JSON path of the offending field, "(body)", "(path)", a parameter or header name'}
        hint: {type: string}
        instance: {type: string}
        request_id: {type: string}
        errors: {type: array, items: {type: object, properties: {field: {type: string}, message: {type: string}}}}
        job_id: {type: string}
        holder: {type: object}
    Status: {type: object, properties: {status: {type: string}}}
    Version: {type: object, properties: {name: {type: string}, version: {type: string}, api: {type: string}, schema_version: {type: integer}, started_at: {type: string}, simulated: {type: boolean}}}
    AuditEntry: {type: object, properties: {seq: {type: integer}, at: {type: string}, client: {type: string}, request_id: {type: string}, method: {type: string}, path: {type: string}, status: {type: integer}}}
    DeviceStatus: {type: object, properties: {camera: {type: object}, robot: {type: object, properties: {touch_sigma_mm: {type: [number, 'null'], description: "the arm's stated 1σ of a TCP touch (mm); touch points recorded from the robot carry it as their sigma"}}}, holder: {type: [object, 'null']}}}
    Units:
      type: object
      properties:
        length: {type: string, enum: [mm, m]}
        angle: {type: string, enum: [deg, rad]}
    Rotation: {type: string, enum: ['Rx*Ry*Rz', 'Rz*Ry*Rx', kuka-abc, 'Rz*Ry*Rz', rotvec, quaternion]}
    Pose: {type: array, items: {type: number}, minItems: 6, maxItems: 7, description: '[x, y, z, rotation...] of the end (flange) in the base frame'}
    PoseDocument: {type: object, properties: {pose: {$ref: '#/components/schemas/Pose'}, rotation: {$ref: '#/components/schemas/Rotation'}, units: {$ref: '#/components/schemas/Units'}}}
    MoveRequest:
      type: object
      required: [pose]
      additionalProperties: false
      properties:
        pose: {$ref: '#/components/schemas/Pose'}
        rotation: {$ref: '#/components/schemas/Rotation'}
        units: {$ref: '#/components/schemas/Units'}
    SolverMethod: {type: string, enum: [svd, danish-svd, huber-svd, igg1-svd, igg3-svd, lm, danish-dq, robust]}
    Board: {type: object, description: board document (docs/vision.md), properties: {rows: {type: integer}, cols: {type: integer}, spacing_mm: {type: number}, circle_diameter_mm: {type: number}, origin_diameter_mm: {type: number}, cross: {type: boolean}, cross_line_width_mm: {type: number}, margin_mm: {type: number}, polarity: {type: string}, page: {type: string}}}
    CalibrationCreate:
      type: object
      required: [units, rotation]
      additionalProperties: false
      properties:
        name: {type: string}
        units: {$ref: '#/components/schemas/Units'}
        rotation: {$ref: '#/components/schemas/Rotation'}
        board: {$ref: '#/components/schemas/Board'}
        solver: {type: object, description: solver options of the problem document}
        poses: {type: array, items: {$ref: '#/components/schemas/Pose'}, description: taught poses for POST .../start}
        touch_sigma: {type: number, exclusiveMinimum: 0, description: "1σ per coordinate of the TCP touches in the calibration's length unit (e.g. from handeye tcp); with the plane lookup's point covariances the robust method finishes with the joint refinement (docs/solver.md). A touch point's own sigma overrides it"}
    Calibration:
      allOf:
        - {$ref: '#/components/schemas/CalibrationCreate'}
        - type: object
          properties:
            id: {type: string}
            created_at: {type: string}
            capture_count: {type: integer}
            touch_point_count: {type: integer}
            results: {type: array, items: {type: object}}
            active: {type: boolean}
    Capture:
      type: object
      properties:
        id: {type: string}
        pose: {$ref: '#/components/schemas/Pose'}
        points: {type: array, items: {type: object, properties: {index: {type: integer}, camera: {type: array, items: {type: number}}, covariance: {$ref: '#/components/schemas/Covariance3'}}}}
        detection: {type: object}
        created_at: {type: string}
        files: {type: object, properties: {intensity: {type: string}, depth: {type: string}, overlay: {type: string}}}
    Snapshot: {type: object, properties: {frame_id: {type: string}, timestamp_ns: {type: integer}, pose: {description: 'the robot end pose at capture (null when the robot is not connected)', oneOf: [{$ref: '#/components/schemas/PoseDocument'}, {type: 'null'}]}, detection: {type: object}, files: {type: object}}}
    CircleRef:
      type: object
      additionalProperties: false
      properties:
        index: {type: integer, minimum: 0}
        corner: {type: string, enum: [upper_left, upper_right, lower_left, lower_right]}
    TouchPointCreate:
      type: object
      additionalProperties: false
      properties:
        index: {type: integer, minimum: 0}
        corner: {type: string, enum: [upper_left, upper_right, lower_left, lower_right]}
        base: {type: array, items: {type: number}, minItems: 3, maxItems: 3, description: base-frame coordinates in the calibration's length unit}
        from: {type: string, enum: [robot, body], description: 'default: body when base is given, else the robot TCP now'}
        sigma: {type: number, exclusiveMinimum: 0, description: "this touch's 1σ per coordinate (length unit); default the calibration's touch_sigma"}
    TouchPoint: {type: object, properties: {index: {type: integer}, base: {type: array, items: {type: number}}, sigma: {type: number}, source: {type: string}, created_at: {type: string}}}
    Covariance3: {type: array, items: {type: number}, minItems: 9, maxItems: 9, description: "covariance of a camera point's error (camera frame, length unit squared), 3x3 row-major, symmetric positive definite"}
    Job:
      type: object
      properties:
        id: {type: string}
        kind: {type: string}
        calibration_id: {type: string}
        state: {type: string, enum: [queued, running, succeeded, failed, cancelled, interrupted]}
        progress: {type: object, properties: {done: {type: integer}, total: {type: integer}}}
        error: {type: string}
        created_at: {type: string}
        updated_at: {type: string}
    Active: {type: object, properties: {calibration_id: {type: string}, result_id: {type: string}, activated_at: {type: string}, result: {$ref: '#/components/schemas/ResultDocument'}}}
    ProblemDocument:
      type: object
      description: problem document (docs/documents.md)
      required: [units, rotation, touch_points, captures]
      properties:
        units: {$ref: '#/components/schemas/Units'}
        rotation: {$ref: '#/components/schemas/Rotation'}
        touch_points: {type: array, items: {type: object, properties: {index: {type: integer}, base: {$ref: '#/components/schemas/Point3'}, sigma: {type: number, exclusiveMinimum: 0}}}}
        captures: {type: array, items: {type: object, properties: {id: {type: string}, pose: {$ref: '#/components/schemas/Pose'}, points: {type: array, items: {type: object, properties: {index: {type: integer}, camera: {$ref: '#/components/schemas/Point3'}, covariance: {$ref: '#/components/schemas/Covariance3'}}}}}}}
        solver: {type: object, description: solver options}
    ResultDocument: {type: object, description: 'result document (docs/documents.md); camera_to_end.matrix is the 4x4 transform'}
    SimTruth: {type: object, properties: {camera_to_end: {type: object}, board: {type: object}, peaches: {type: array, items: {type: object, properties: {center_base: {type: array, items: {type: number}}, radius: {type: number}}}}, taught_poses: {type: array}, picking_pose: {$ref: '#/components/schemas/Pose'}, robot_format: {type: object}}}
    LocalizeRequest:
      type: object
      additionalProperties: false
      description: empty to capture now; or one stored frame
      properties:
        frame_id: {type: string, description: a snapshot of POST /v1/camera/capture or POST /v1/localize}
        calibration_id: {type: string, description: 'with capture_id: a capture of this calibration'}
        capture_id: {type: string}
    Point3: {type: array, items: {type: number}, minItems: 3, maxItems: 3}
    NullablePoint3: {oneOf: [{$ref: '#/components/schemas/Point3'}, {type: 'null'}]}
    Peach:
      type: object
      properties:
        id: {type: integer, description: '1-based, by decreasing score'}
        center_camera: {$ref: '#/components/schemas/Point3'}
        center_end: {$ref: '#/components/schemas/Point3'}
        center_base: {$ref: '#/components/schemas/NullablePoint3'}
        centroid_camera: {$ref: '#/components/schemas/Point3'}
        centroid_end: {$ref: '#/components/schemas/Point3'}
        centroid_base: {$ref: '#/components/schemas/NullablePoint3'}
        radius: {type: number}
        score: {type: number}
        box: {type: array, items: {type: integer}, minItems: 4, maxItems: 4, description: '[x, y, w, h] pixels'}
        points: {type: integer, description: surface points of the fit}
        occluded: {type: boolean}
        visible_fraction: {type: number}
        fit: {type: string, enum: [silhouette, sphere]}
        fit_rms: {type: number}
        flags: {type: array, items: {type: string, enum: [occluded, split, depth_split, merged_fragments, truncated, radius_at_bound]}}
        grasp:
          type: object
          properties:
            point_end: {$ref: '#/components/schemas/Point3'}
            point_base: {$ref: '#/components/schemas/NullablePoint3'}
            approach_end: {$ref: '#/components/schemas/Point3'}
            approach_base: {$ref: '#/components/schemas/NullablePoint3'}
    Localization:
      type: object
      description: the localization document of docs/localization.md, plus where it came from
      properties:
        success: {type: boolean}
        units: {$ref: '#/components/schemas/Units'}
        rotation: {$ref: '#/components/schemas/Rotation'}
        detections: {type: integer}
        peaches: {type: array, items: {$ref: '#/components/schemas/Peach'}}
        camera_to_base: {oneOf: [{$ref: '#/components/schemas/Pose'}, {type: 'null'}]}
        diagnostics: {type: array, items: {type: object}}
        id: {type: string, description: this localization (its overlay)}
        frame_id: {type: [string, 'null'], description: the snapshot localized (null for a calibration capture)}
        hand_eye: {type: object, properties: {calibration_id: {type: string}, result_id: {type: string}}}
        files: {type: object, properties: {overlay: {type: string}}}
