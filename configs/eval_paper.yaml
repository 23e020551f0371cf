# Safety and economy (paper §V-B, Table IV), paper protocol: one fixed 150 s leader profile
# from the real data — the leaders of the four longest NGSIM I-80 events (ids 156, 370, 66,
# 293) stitched with 5 s speed blends, first 300 steps — and one case per NGSIM driver whose
# calibrated IDM time headway T lies in [0.5, 3] s (the paper's 1626 "driving preferences";
# this extract has 403 events). s_pc(0) = 15 m, all disturbances on, seed 1000 + case.
# Every case runs at the paper's d0 = 0 and at the safe d0 = 3 m (SPEC §2), side by side.
# The world section must match the training configs (configs/paper_rmpc_rl.yaml, paper_rl.yaml).
#   ecodrive evaluate configs/eval_paper.yaml --out results/eval_paper \
#     --policy rmpc_rl=runs/paper_rmpc_rl_s1/policy.pt --policy rl=runs/paper_rl_s1/policy.pt
# Without policies:  --set 'eval.controllers=[idm, "idm_c:idm:C", rmpc]'
name: eval_paper
seed: 1
world:
  disturbance:
    # The paper's preview (SPEC §3): the recorded leader's own future accelerations plus
    # noise. The built-in default is a predictor a CAV can run (constant_speed).
    predictor: noisy_truth
  scenario: C
  episode_steps: 300
mpc:
  # The paper's certification formulation (SPEC §9; lib/safety/README.md). The built-in
  # defaults are the safe formulation (brake-savability invariant, realizable predictor).
  x2_max_hard: true
  terminal_set: nominal
  stop_aware: false
  preview_memory: false
  backup: linear_feedback
  brake_savable: false
  respect_speed_limit: false
  shift_warm_start: true   # the solver path of 48c5bb6 (same optimum, other rounding)
  horizon: 50
eval:
  protocol: paper
  # idm: scenario A (no CAV, the HDV follows the PV); idm_c: a human (IDM, T = world.idm.time_headway)
  # in the CAV slot of scenario C, the human baseline of the holistic figure.
  controllers: ["idm", "idm_c:idm:C", "rmpc", "rmpc_rl", "rl"]
  calibration_file: ngsim_i80_events/events.csv
  time_headway_min: 0.5
  time_headway_max: 3.0
  leader:
    source: ngsim_events
    ids: [156, 370, 66, 293]
    window_start: 0.0
    window_length: 150.0
    stitch: true
    stitch_blend: 5.0
  episode_steps: 300
  gap_pc: 15.0
  standstill_distances: [0.0, 3.0]
  transient_s: 10.0
  seed: 1000
  threads: 2
  trajectory_time_headways: [1.2]
