# The teleoperated touch of experiments/teleoperated_touch.yaml driven by a recorded hand force instead of the
# operator model (docs/operator_input.md): the CSV's path is relative to this file.
experiment:
  kind: teleoperation
  name: operator_input_touch
operator:
  input: data/operator_hand_force.csv
