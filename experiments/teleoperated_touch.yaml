# The operator approaches, touches and leaves a silicon-dioxide surface with a silicon tip through the scaled
# force-reflecting controller and feels the scaled force curve (Sitti & Hashimoto's experiment).
# The session is the reference touch of session/touch_scenario.h (docs/models.md §12 defaults); see
# experiments/teleoperated_touch.md. Run: nanoteleop run experiments/teleoperated_touch.yaml
experiment:
  kind: teleoperation
  name: teleoperated_touch
run:
  seed: 1
loop:
  rate: 1 kHz
slave:
  model: quasi_static
cantilever:
  stiffness: 0.2 N/m
interaction:
  capillary:
    enabled: true
controller:
  architecture: force_reflecting
  virtual_damping: 0.5 N*s/m
  force_filter_cutoff: 200 Hz
scaling:
  position: 1e-6
  position_lateral: 1e-5
  force: 1e8
logging:
  every: 1
