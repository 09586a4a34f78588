# The threaded pipeline (docs/architecture.md, Stages and threads): one queue per stage edge, a
# deadline per stage and the oneTBB arena of the stages that run parallel loops. Read by
# semex::pipeline::PipelineConfig.
pipeline:
  push_timeout_ms: 5       # block policy: a waiting producer re-checks the stop flag this often, [1, 1000]
  stop_timeout_ms: 1000    # how long a stop waits for the stage threads to finish, [1, 600000]
  # The simulated camera of the threaded `semex run` (`semex profile` and `semex stress`
  # always pace in real time, at their --rate):
  #   real_time  frames at camera.rate_hz on the wall clock, as a camera (never early)
  #   fast       as fast as the pipeline takes them; the simulator waits for the pipeline and,
  #              at the end of a path, for the planner (its clock counts frames)
  pacing: fast
  # The capture stage's checks of every frame (rejected with a reason: bad_pose, wrong_size,
  # stale_stamp for a stamp not after the last accepted one, pose_jump for motion faster than
  # these bounds since the last accepted frame). The simulated vehicle flies at 1 m/s, 45 deg/s.
  # After a relocalisation (the pose estimate corrected in one step) or a clock restart, the
  # rejected frames that agree with each other make a new track; once it is
  # relocalise_after_frames long it becomes the reference (logged, counted in summary.json).
  capture_checks:
    max_speed_mps: 20.0          # (0, 1e6]
    max_yaw_rate_deg_s: 720.0    # (0, 1e6]
    relocalise_after_frames: 10  # 0 (never) or [2, 100000]
  replan_lead_s: 1.0       # real_time: replan this long (s of flight) before the path ends, [0, 30]
  # Per edge: capacity (frames, [1, 1024]) and policy:
  #   block        the producer waits for room (backpressure; no frame is lost)
  #   drop_newest  a full queue drops the new frame (counted, reason "full")
  #   latest       the queue keeps the newest frames: a full queue drops its oldest to make
  #                room (reason "full"), and the consumer takes the newest and drops the
  #                older ones (reason "superseded")
  # Lossless by default: the simulator can wait, and a run without drops builds the same map
  # as the sequential mode. A real camera, which cannot be paused, wants drop_newest or latest
  # on capture_to_segmentation.
  edges:
    capture_to_segmentation: {capacity: 4, policy: block}
    segmentation_to_projection: {capacity: 4, policy: block}
    projection_to_fusion: {capacity: 4, policy: block}
    fusion_to_planning: {capacity: 4, policy: block}
  # Per stage: budget_ms, the deadline of one frame's service time (misses are counted,
  # (0, 60000]); tbb_threads, the oneTBB arena of the stages with parallel loops
  # (0 = oneTBB's default, all cores; else [1, 256]), sized so stages do not starve each other.
  stages:
    capture: {budget_ms: 33.3}                 # one frame period at 30 Hz
    segmentation: {budget_ms: 30.0, tbb_threads: 2}
    projection: {budget_ms: 10.0, tbb_threads: 2}
    fusion: {budget_ms: 10.0, tbb_threads: 2}
    planning: {budget_ms: 30.0, tbb_threads: 2}
