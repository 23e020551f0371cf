# Tiny per-event evaluation for tests and CI: 4 NGSIM events with their own leaders.
#   ecodrive evaluate configs/quick_eval_per_event.yaml --out /tmp/quick_eval_per_event
name: quick_eval_per_event
seed: 1
mpc:
  horizon: 10
eval:
  protocol: per_event
  controllers: [idm, rmpc]
  max_cases: 4
  episode_steps: 60
  transient_s: 5.0
