# RMPC-certified TD3 for traffic (issue 24 item 1): the CAV should use less energy than the
# human it replaces (idm_c single-lane, idm in SUMO) at the human's traffic efficiency, behind
# leaders it cannot see ahead of.
# What differs from configs/pool_rmpc_rl.yaml, and why:
#   - world.reward.efficiency hinge: r_t charges the excess e = max(0, s_pc − (3 m + 1.2 s · v_c)),
#     the gap beyond a human driver's (the IDM equilibrium s0 + T v of world.idm at T = 1.2 s, with the
#     certifier's d0 = 3 m as s0). The paper's cliff at TG 2.5 s made the pool policies ride at
#     TG ≈ 2.1–2.5 s, 0.4–1 s behind idm_c (results/eval_oracle_free), i.e. bought energy with
#     gap; the hinge charges every metre beyond the human's gap and nothing below it, so a
#     smoothing buffer is allowed but paid for: α_t = 0.05 per m and step, so 5 m beyond the
#     reference costs 0.25 per step, what 15 kW of motor power costs (α_c = 1/30000 per J,
#     τ = 0.5 s). Measured in this session's seed-1 trials: α_t = 0.02 was too weak a reason to
#     catch up under γ = 0.9 (the policy fell hundreds of metres behind); a quadratic term
#     (α_t e + 0.002 e²) made early-exploration returns of −1e6 (km behind under random
#     actions), a critic target scale that a linear term avoids.
#   - leaders include highway speeds: SUMO's Krauss drivers recorded on training seeds (mean
#     23 m/s) and synthetic leaders up to 30 m/s (the NGSIM events are congested, 8 m/s on
#     average). Paths starting with ./ are relative to the working directory: run from the
#     repository's root.
#   - controllers.policy_keep_up: the policy may not fall behind a 2.5 s time gap (3 m + 2.5 s · v_c,
#     the paper's efficiency band and the clairvoyant bound's): beyond it its proposal is raised to
#     at least the acceleration that reaches the leader's speed + up to 1 m/s in 2 s. The hinge
#     alone did not stop the policies falling back (session 8's policies: mean time gaps of 5–389 s
#     behind the long cycles, rolling bottlenecks in SUMO; results/traffic/README.md): under
#     γ = 0.9 the critic sees ~10 steps, in which catching up costs energy now and the hinge's
#     saving is small. The guard applies in training, validation, evaluation and SUMO alike (the
#     policy's settings file carries it).
#   - train.stored_action u_L (the actor's own noisy action; the pool configs store u_s): with the
#     guard raising most of a lagging policy's proposals, storing u_s left the critic no sample
#     of the actions the actor proposed, and in a first run with u_s (seed 1) its Q estimate
#     grew to +4000 on negative rewards while the actor saturated; with u_L the guard and the
#     certifier are part of the environment the critic learns, and Q stayed at −6 to −8.
#   - the certifier and predictor are those a car can run and that the SUMO and drive-cycle
#     evaluations use: the default safe formulation (brake-savable invariant, speed-limit row),
#     world.disturbance.predictor constant_speed, mpc.objective min_intervention.
# Policies: results/policies/traffic_rmpc_rl_keepup_s{1,2,3}.best.pt are this version's;
# traffic_rmpc_rl_s{1,2,3}.best.pt came from the version before the guard (its resolved configs:
# results/traffic/training/). results/traffic/README.md has both.
# Selection on the NGSIM VALIDATION split only (event_id mod 5 == 3); the test events, NYCC,
# US06, the platoons and the SUMO evaluation seeds 1-3 are never used in training or selection.
#   ecodrive train configs/traffic_rmpc_rl.yaml --out runs/traffic_rmpc_rl_s1   (--set seed=2 ...)
name: traffic_rmpc_rl
seed: 1
world:
  scenario: C
  episode_steps: 300
  disturbance:
    predictor: constant_speed
  reward:
    energy_clip: 10.0
    efficiency: hinge
    alpha_t: 0.05
    time_gap_threshold: 1.2
    hinge_standstill_gap: 3.0
  leader:
    source: pool
    pool_files:
      - ngsim_i80_events/events.csv
      - drive_cycles/udds.csv
      - drive_cycles/hwfet.csv
      - drive_cycles/la92.csv
      # SUMO's human drivers at highway speed (configs/sumo_highway.yaml, idm CAVs, TRAINING
      # seeds 101 and 102 only; results/traffic/leaders/README.md): 66 leader stretches of
      # 61–112 s, stitched into 150 s profiles
      - ./results/traffic/leaders/recorded_leaders_s101.csv
      - ./results/traffic/leaders/recorded_leaders_s102.csv
    split:
      modulus: 5
      residues: [0, 1, 2]
    pool_synthetic: 12
    synthetic:
      duration: 300.0
      initial_speed: 15.0
      max_speed: 30.0
    stitch_blend: 5.0
    window_start: 0.0
    window_length: 150.0
mpc:
  horizon: 50
  threads: 1
  r_l: 50.0
  objective: min_intervention
  intervention_regularizer: 1.0e-3
controllers:
  policy_keep_up:
    enabled: true
td3:
  replay_capacity: 20000
  gamma: 0.9
  batch_size: 16
  actor_lr: 1.0e-5
  critic_lr: 2.0e-5
  target_rate: 0.005
  policy_delay: 2
  exploration_initial: 1.0
  exploration_decay: 0.9992
  target_noise: 0.1
  target_noise_clip: 0.1
train:
  algorithm: rmpc_rl
  episodes: 5000
  num_envs: 1
  stored_action: u_L
  checkpoint:
    every_episodes: 100
    keep: 3
  validation:
    every_episodes: 50
    cases: 36
    metric: holistic_kj_per_km_steady
    transient_s: 10.0
    # the hinge's reference gap at the validation leaders' mean speed (8.4 m/s) is 13 m; a
    # policy more than 5 m behind it on average is not chosen
    max_mean_gap_pc: 18.0
    start_episode: 2500
    keep_policies: true
    own_leader: true
    leader:
      source: pool
      pool_files: [ngsim_i80_events/events.csv]
      split:
        modulus: 5
        residues: [3]
      stitch_blend: 5.0
      window_length: 150.0
