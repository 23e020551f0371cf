name: eval_pool_test_events
seed: 1
data_dir: /work/shared/data
world:
  scenario: C
  episode_steps: 300
  dynamics:
    tau: 0.5
    headway: 0.5
    standstill_distance: 3
    collision_gap: 0
  initial:
    gap_pc: 20
    gap_ch: 20
    speed_diff_pc: 1.6415999999999999
    speed_c: 8.5
    speed_h: 8
    derive_from_leader: true
  disturbance:
    enabled: true
    predictor: constant_speed
    prediction_sigma: 0.10000000000000001
    prediction_bound: 0.20000000000000001
    measurement_bound_s: 0.10000000000000001
    measurement_bound_v: 0.20000000000000001
    pv_noise: transition
    hdv_sigma: 0.10000000000000001
    hdv_bound: 0.050000000000000003
    beyond_mpc_bound: false
  energy:
    p00: 110.3
    p10: 422.89999999999998
    p20: -0.027900000000000001
    p30: 0.35570000000000002
    p01: 1213
    p11: 2484
    p21: 1.3740000000000001
    p31: 0
    p02: 2911
    p12: 25.190000000000001
    p22: 0
    p32: 0
  idm:
    max_accel: 4
    exponent: 4
    desired_speed: 25
    min_gap: 2
    comfortable_decel: 5
    time_headway: 1.2
    gap_guard: 0.10000000000000001
  drivers:
    time_headway_min: 0.5
    time_headway_max: 3
    count: 100
    sample: true
  estimator:
    initial: 1
    min: 0.5
    max: 3
    window: 0
    min_samples: 3
  reward:
    alpha_c: 3.3333333333333335e-05
    alpha_h: 3.3333333333333335e-05
    alpha_t: 0.040000000000000001
    energy_clip: 1
    efficiency: cliff
    time_gap_threshold: 2.5
    hinge_standstill_gap: 3
    alpha_t2: 0
    ttc_threshold: 4
    ttc_floor: 0.01
    collision_penalty: -500
  leader:
    source: synthetic
    file: ""
    ids:
      []
    window_start: 0
    window_length: 0
    pool_size: 8
    stitch: false
    stitch_blend: 5
    stitch_accel_bound: 4.5
    accel_limit: 30
    synthetic:
      duration: 200
      initial_speed: 10
      max_speed: 20
      max_accel: 2
      max_decel: 3
      max_jerk: 2
      stop_probability: 0.14999999999999999
    split:
      modulus: 0
      residues:
        []
    pool_files:
      []
    pool_synthetic: 0
mpc:
  horizon: 50
  q1: 1
  q2: 1
  r: 1
  r_l: 50
  objective: min_intervention
  intervention_regularizer: 0.001
  disturbance_bound: 0.29999999999999999
  x1_min: -2
  x2_min: -5
  x2_max: 5
  u_min: -3
  u_max: 3
  mrpi_epsilon: 0.0001
  terminal_max_iterations: 500
  solver: active_set
  active_set_max_iterations: 0
  shift_warm_start: false
  x2_max_hard: false
  terminal_set: robust
  terminal_leader_decel: 1.5
  stop_aware: true
  preview_memory: true
  backup: brake
  leader_decel_max: 4.5
  brake_savable: true
  brake_savable_margin: 0.5
  respect_speed_limit: true
  speed_limit: 0
  threads: 2
  ipopt:
    tol: 1e-08
    max_cpu_time: 0.20000000000000001
    max_iter: 100
    print_level: 0
    warm_start: true
td3:
  replay_capacity: 20000
  gamma: 0.90000000000000002
  batch_size: 16
  actor_lr: 1.0000000000000001e-05
  critic_lr: 2.0000000000000002e-05
  target_rate: 0.0050000000000000001
  policy_delay: 2
  exploration_initial: 1
  exploration_decay: 0.99919999999999998
  target_noise: 0.10000000000000001
  target_noise_clip: 0.10000000000000001
  hidden:
    - 256
    - 128
  action_max: 3
  warmup_transitions: 16
  updates_per_transition: 1
  update_threads: 1
  observation_offset:
    - 20
    - 20
    - 0
    - 10
    - 10
  observation_scale:
    - 20
    - 20
    - 5
    - 10
    - 10
train:
  algorithm: rmpc_rl
  episodes: 5000
  num_envs: 8
  stored_action: u_L
  checkpoint:
    every_episodes: 100
    keep: 3
  validation:
    every_episodes: 0
    cases: 0
    metric: return
    transient_s: 10
    max_mean_gap_pc: 0
    start_episode: 0
    seed: 424242
    keep_policies: false
    own_leader: false
    leader:
      source: synthetic
      file: ""
      ids:
        []
      window_start: 0
      window_length: 0
      pool_size: 8
      stitch: false
      stitch_blend: 5
      stitch_accel_bound: 4.5
      accel_limit: 30
      synthetic:
        duration: 200
        initial_speed: 10
        max_speed: 20
        max_accel: 2
        max_decel: 3
        max_jerk: 2
        stop_probability: 0.14999999999999999
      split:
        modulus: 0
        residues:
          []
      pool_files:
        []
      pool_synthetic: 0
eval:
  protocol: per_event
  controllers:
    - idm_c:idm:C
    - rmpc
    - g1:rmpc_rl
    - g2:rmpc_rl
    - g3:rmpc_rl
  policies:
    []
  calibration_file: ngsim_i80_events/events.csv
  event_split:
    modulus: 5
    residues:
      - 4
  time_headway_min: 0.5
  time_headway_max: 3
  max_cases: 0
  leader:
    source: ngsim_events
    file: ""
    ids:
      - 156
      - 370
      - 66
      - 293
    window_start: 0
    window_length: 150
    pool_size: 8
    stitch: true
    stitch_blend: 5
    stitch_accel_bound: 4.5
    accel_limit: 30
    synthetic:
      duration: 200
      initial_speed: 10
      max_speed: 20
      max_accel: 2
      max_decel: 3
      max_jerk: 2
      stop_probability: 0.14999999999999999
    split:
      modulus: 0
      residues:
        []
    pool_files:
      []
    pool_synthetic: 0
  leader_id: -1
  leader_files:
    []
  leader_time_headways:
    - 1.2
  leader_window_start: 0
  leader_window_length: 0
  episode_steps: 0
  gap_pc: 15
  start: gap_pc
  standstill_distances:
    - 3
  transient_s: 10
  seed: 2000
  threads: 2
  trajectory_time_headways:
    - 1.2
cosim:
  scenario: traffic
  controllers:
    - idm
    - rmpc
  policies:
    []
  duration_s: 600
  seed: 1
  network:
    main_lanes: 2
    main_length: 1000
    ramp_length: 300
    merge_length: 300
    out_length: 1200
    speed_limit: 30
    ramp_speed_limit: 25
  main_flow: 1800
  ramp_flow: 400
  cav_penetration: 0.10000000000000001
  human:
    car_follow_model: Krauss
    accel: 2.6000000000000001
    decel: 4.5
    sigma: 0.5
    tau: 1
    min_gap: 2.5
    length: 5
    speed_factor: 1
    speed_dev: 0.10000000000000001
    lc_assertive: 1
  cav_length: 5
  predictor: constant_speed
  lookahead_m: 150
  free_road_leader: equilibrium
  cav_speed_limit: 0
  event_margin_m: 1
  trace_before_s: 5
  trace_after_s: 20
  trace_all_events: false
  record_leaders: false
  record_leaders_min_s: 60
  scripted_cut_in:
    time_s: 20
    gap_m: 8
    speed_delta: 2
    speed: 20
    leader_gap_m: 40
    follower_gap_m: 25
  ring:
    length_m: 230
    vehicles: 22
    cavs: 1
    speed_limit: 30
    accel_noise: 0.29999999999999999
    warmup_s: 300
    measure_after_s: 60
    braking_decel: 1
    trajectory_period_s: 1
falsify:
  controllers:
    - rmpc
    - adversarial_max
    - adversarial_random
  predictors:
    - constant_speed
    - constant_accel
    - noisy_truth
  standstill_distances:
    - 0
    - 3
  noise:
    - measurement_optimistic
    - measurement_vertices
  families:
    - stop_and_go
    - oscillation
    - hard_stop
    - random_piecewise
  leader_accel_max: 2.5
  leader_decel_extra: 0
  speed_max: 35
  hard_stop_speed_min: 20
  duration: 60
  start_gap_range: 40
  random_candidates: 600
  improvement_steps: 200
  improvement_sigma: 0.14999999999999999
  seed: 1
controllers:
  follower_stopper:
    command_speed: 30
  policy_keep_up:
    enabled: true
    time_gap_max: 2.5
    standstill_gap: 3
    catch_up_speed: 1
    catch_up_distance: 23
    response_time: 2
