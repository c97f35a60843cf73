openapi: 3.0.3
info:
  title: tandem planning service
  version: 0.1.0
  license:
    name: see the repository
    url: https://github.com/
  description: >
    Trajectory plans for cooperating mobile manipulators (`tandem serve`). Plans run in worker
    processes (at most --workers at a time); results are fetched by id. Every 4xx/5xx answer has
    an Error body. With --auth-token-file every operation but getHealth needs
    `Authorization: Bearer <token>`. See docs/service-api.md.
servers:
  - url: http://127.0.0.1:8080
    description: tandem serve on the loopback interface (TLS through a reverse proxy, docs/service-api.md)
security:
  - bearerAuth: []
paths:
  /healthz:
    get:
      operationId: getHealth
      summary: Liveness and load
      description: Open without a token, so that monitors need none.
      security: []
      responses:
        "200":
          description: The service is up
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Health"}
        "405": {$ref: "#/components/responses/Error"}
        "503": {$ref: "#/components/responses/Error"}
  /v1/scenes:
    get:
      operationId: listScenes
      summary: Scene names under the scene root
      responses:
        "200":
          description: Names usable as `scene` in a plan request
          content:
            application/json:
              schema:
                type: object
                required: [scenes]
                properties:
                  scenes: {type: array, items: {type: string}, example: [paper-case1, paper-case2]}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "503": {$ref: "#/components/responses/Error"}
  /v1/plans:
    post:
      operationId: submitPlan
      summary: Submit a plan
      requestBody:
        required: true
        content:
          application/json:
            schema: {$ref: "#/components/schemas/PlanRequest"}
      responses:
        "202":
          description: Queued
          headers:
            Location: {schema: {type: string}, description: "/v1/plans/{id}"}
          content:
            application/json:
              schema: {$ref: "#/components/schemas/PlanStatus"}
        "400": {$ref: "#/components/responses/Error"}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "403": {$ref: "#/components/responses/Error"}
        "404": {$ref: "#/components/responses/Error"}
        "408": {$ref: "#/components/responses/Error"}
        "413": {$ref: "#/components/responses/Error"}
        "415": {$ref: "#/components/responses/Error"}
        "429": {$ref: "#/components/responses/Error"}
        "503": {$ref: "#/components/responses/Error"}
  /v1/plans/{id}:
    parameters:
      - {$ref: "#/components/parameters/PlanId"}
    get:
      operationId: getPlan
      summary: Status and progress of a plan
      responses:
        "200":
          description: Status
          content:
            application/json:
              schema: {$ref: "#/components/schemas/PlanStatus"}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "404": {$ref: "#/components/responses/Error"}
    delete:
      operationId: cancelPlan
      summary: Cancel a queued or running plan
      responses:
        "200":
          description: Was queued; now cancelled
          content:
            application/json:
              schema: {$ref: "#/components/schemas/PlanStatus"}
        "202":
          description: Running; asked to stop (ends as cancelled)
          content:
            application/json:
              schema: {$ref: "#/components/schemas/PlanStatus"}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "404": {$ref: "#/components/responses/Error"}
        "409": {$ref: "#/components/responses/Error"}
  /v1/plans/{id}/trajectory:
    parameters:
      - {$ref: "#/components/parameters/PlanId"}
      - {$ref: "#/components/parameters/Format"}
    get:
      operationId: getTrajectory
      summary: The sampled trajectory (trajectory.csv, or its JSON form)
      responses:
        "200":
          description: Trajectory
          content:
            application/json:
              schema: {$ref: "#/components/schemas/Trajectory"}
            text/csv:
              schema: {type: string}
        "400": {$ref: "#/components/responses/Error"}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "404": {$ref: "#/components/responses/Error"}
        "409": {$ref: "#/components/responses/Error"}
  /v1/plans/{id}/clearance:
    parameters:
      - {$ref: "#/components/parameters/PlanId"}
      - {$ref: "#/components/parameters/Format"}
    get:
      operationId: getClearance
      summary: Collision-clearance report (clearance.json or clearance.csv)
      responses:
        "200":
          description: Clearance report, as written by `tandem plan`
          content:
            application/json:
              schema: {type: object}
            text/csv:
              schema: {type: string}
        "400": {$ref: "#/components/responses/Error"}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "404": {$ref: "#/components/responses/Error"}
        "409": {$ref: "#/components/responses/Error"}
  /v1/plans/{id}/summary:
    parameters:
      - {$ref: "#/components/parameters/PlanId"}
    get:
      operationId: getSummary
      summary: summary.json of the plan
      responses:
        "200":
          description: Summary (status, constraint measures, every parameter used)
          content:
            application/json:
              schema: {type: object}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "404": {$ref: "#/components/responses/Error"}
        "409": {$ref: "#/components/responses/Error"}
  /v1/plans/{id}/report:
    parameters:
      - {$ref: "#/components/parameters/PlanId"}
    get:
      operationId: getReport
      summary: HTML report of a finished plan (the page `tandem report` writes)
      responses:
        "200":
          description: report.html, self-contained
          content:
            text/html:
              schema: {type: string}
        "401": {$ref: "#/components/responses/Unauthorized"}
        "404": {$ref: "#/components/responses/Error"}
        "409": {$ref: "#/components/responses/Error"}
components:
  parameters:
    PlanId:
      name: id
      in: path
      required: true
      schema: {type: string, example: 286fbb2bc0d974da}
    Format:
      name: format
      in: query
      required: false
      description: "json (default) or csv; without it, `Accept: text/csv` selects csv"
      schema: {type: string, enum: [json, csv]}
  securitySchemes:
    bearerAuth:
      type: http
      scheme: bearer
      description: The token of the file given to `tandem serve --auth-token-file` (compared in constant time).
  responses:
    Error:
      description: The request was refused; the message names the problem
      content:
        application/json:
          schema: {$ref: "#/components/schemas/Error"}
    Unauthorized:
      description: No valid bearer token (the service runs with --auth-token-file)
      headers:
        WWW-Authenticate: {schema: {type: string, example: 'Bearer realm="tandem"'}, description: The scheme to use}
      content:
        application/json:
          schema: {$ref: "#/components/schemas/Error"}
  schemas:
    Error:
      type: object
      required: [error]
      properties:
        error:
          type: object
          required: [code, message]
          properties:
            code:
              type: string
              enum: [bad_request, invalid_json, invalid_request, invalid_scene_name, invalid_scene, invalid_override,
                     invalid_format, unauthorized, path_outside_scene_root, scene_not_found, plan_not_found, no_clearance,
                     not_found, method_not_allowed, request_timeout, plan_not_done, plan_finished, payload_too_large,
                     unsupported_media_type, queue_full, shutting_down, too_many_connections, internal_error]
            message:
              type: string
              example: "scene_yaml: generator.gains.lambda_L: expected a positive number, got -1.0"
    Pose:
      type: array
      description: "[x_m, y_m, phi_rad]"
      items: {type: number}
      minItems: 3
      maxItems: 3
    PlanRequest:
      type: object
      additionalProperties: false
      description: Exactly one of scene, scene_yaml, scene_json.
      properties:
        scene: {type: string, description: Name under the scene root (.yaml optional), example: paper-case1}
        scene_yaml: {type: string, description: "Scene file text (tandem-scene/1, docs/scene-format.md)"}
        scene_json: {type: object, description: The scene as JSON (numbers as JSON numbers)}
        method: {type: string, enum: [leader-follower, centralized]}
        reading: {type: string, enum: [literal, time-scaling]}
        gains: {type: string, enum: [constant, auto]}
        timing: {type: string, enum: [paper, optimal], description: "timing.mode (tandem plan --timing): optimal re-times the generator's path under the torque limits"}
        route: {type: string, enum: [straight, auto, waypoints], description: "task.route.mode (tandem plan --route); waypoints needs task.route.waypoints"}
        task:
          type: object
          additionalProperties: false
          properties:
            goal: {$ref: "#/components/schemas/Pose"}
            start: {$ref: "#/components/schemas/Pose"}
    PlanStatus:
      type: object
      required: [id, state, scene, method, cancel_requested, queued_s, running_s, progress, links]
      properties:
        id: {type: string}
        state: {type: string, enum: [queued, running, done, failed, cancelled]}
        scene: {type: string}
        method: {type: string, enum: [leader-follower, centralized]}
        cancel_requested: {type: boolean}
        queued_s: {type: number}
        running_s: {type: number}
        progress:
          type: object
          properties:
            t_s: {type: number, description: Motion time reached}
            time_limit_s: {type: number}
            goal_distance_m: {type: number, nullable: true, description: "||f_1 - p_f||"}
        plan:
          type: object
          description: Present when state is done
          properties:
            status: {type: string, enum: [converged, singular, joint_limit_reached, contact, not_converged, compute_time_limit, cancelled, clearance_violated, diverged, no_route, integrator_failure]}
            message: {type: string}
            converged: {type: boolean}
            limits_satisfied: {type: boolean}
            clearance_ok: {type: boolean, nullable: true, description: "every checked pair at least delta apart at every sample (null: no collision geometry)"}
            final_time_s: {type: number}
            samples: {type: integer}
            compute_time_s: {type: number}
            min_clearance_m: {type: number, nullable: true}
            clearance_violations: {type: integer}
            clearance_warnings:
              description: "doubts about the distances, e.g. a mesh that surrounds another body of a checked pair (FCL measures a mesh by its surface)"
              type: array
              items: {type: string}
        error:
          description: Present when state is failed
          type: object
          properties:
            code:
              type: string
              enum: [invalid_scene, plan_time_limit, worker_crashed, internal_error]
              description: >
                invalid_scene: the planner refused the scene (start in collision, singular start, a collision
                pair naming a body without geometry); plan_time_limit: --max-plan-time passed (clearance
                included); worker_crashed: the plan's worker process ended without a report (a crash inside a
                geometry library); the message says how it ended
            message: {type: string}
        links:
          type: object
          additionalProperties: {type: string}
    Trajectory:
      type: object
      required: [columns, rows]
      properties:
        columns: {type: array, items: {type: string}, description: As the header of trajectory.csv}
        rows:
          type: array
          items: {type: array, items: {type: number, nullable: true}}
    Health:
      type: object
      properties:
        status: {type: string, enum: [ok]}
        workers: {type: integer}
        queued: {type: integer}
        running: {type: integer}
        finished_kept: {type: integer}
        workers_crashed: {type: integer, description: Worker processes that ended without a report since the start}
        worker_peak_rss_kb: {type: integer, description: Largest peak resident set of a worker process so far (kB)}
