# `semex stress` (docs/architecture.md, Faults and stress): the invariant bounds its watchdog checks
# and the parameters of the injected faults. Read by semex::pipeline::StressConfig. Not included
# from default.yaml: only the stress command reads it (from beside the root config file, or
# --stress-config FILE); `--set stress.<key>=value` overrides its keys.
stress:
  sample_period_ms: 50      # watchdog sampling period, [1, 10000]
  warmup_s: 2.0             # memory growth is measured from the first sample after this, [0, 3600]
  memory_growth_mib: 256.0  # bound on resident memory growth after the warm-up, [0, 1e6] MiB
  watchdog_ms: 1000         # no stage may be silent (no frame done) this long while it has frames, [1, 600000]
  stop_latency_ms: 1000     # stop request -> every stage ended and the run returned, [1, 600000]
  faults:
    probability: 0.02       # per frame per enabled fault (a frame carries one at most), (0, 1]
    patch_fraction: 0.25    # nan/zero/inf_depth patches: side as a fraction of the image side, (0, 1]
    pose_jump_m: 10.0       # pose_jump teleport distance, (0, 10000] m
    stall_ms: 200           # stall: how long the stage sleeps (--stall-ms overrides), [0, 60000]
