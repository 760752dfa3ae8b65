# The teleoperated touch of experiments/teleoperated_touch.yaml with the operator following a recorded or scripted
# hand trajectory instead of the touch script (docs/operator_input.md): the CSV's path is relative to this file.
experiment:
  kind: teleoperation
  name: operator_trajectory_touch
operator:
  input: data/operator_hand_trajectory.csv
