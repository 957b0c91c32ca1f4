# The paper's setting: the drone town, A2C with two distance sensors. Every field not named
# here keeps its documented default (see `build/bin/dronerl config --config configs/default.yaml`).
env:
  kind: drone
