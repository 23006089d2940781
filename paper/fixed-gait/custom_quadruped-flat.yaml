# The fixed-gait baseline of the 2-D flat experiments: every design walks the trajectory
# generator and inverse kinematics alone (no policy, nothing adapts), under the
# environment and gains custom_quadruped-2d was trained with, scored as the paper's files
# are (250 steps on 300 environments). Its map sets the fixed-motion answer beside the
# learned one (REPRODUCTION.md, "The fixed-gait baseline"):
#   legforge costmap paper/fixed-gait/custom_quadruped-flat.yaml --grid 9x9 \
#     --objectives C_v,C_tau,C_p --out ~/legforge-runs/fixed-gait/custom_quadruped-flat-seed0
robot:
  type: custom_quadruped
  kp_nm_rad: 300
  kd_nms_rad: 6
  design:
    - type: thigh_length_scale
    - type: shank_length_scale
terrain: {type: flat}
objective: {type: C_v}
environment:
  preset: stride
  frequency_scale_hz: 0.3
  residual_scale_m: 0.1
  linear_tracking_k: 4.0
  yaw_tracking_k: 4.0
  follow_ground: true
  relief_lift: 0.75
adaptation: {num_envs: 300}
evaluation: {steps: 250}
policy: generator
seed: 0
