# vs_planner's parameters (load them as the node's private parameters: <rosparam file="..." command="load"/>
# inside its <node>). Paper B's grid search as the offline office experiment runs it (objsearch experiment
# office): 1 m search cells, the team experiments' sensor (team::TEAM_SENSOR), the convolutional policy from
# the trained 7x7 baseline with a 5x5 kernel, hot spots by 60 seeds and the best Eq. 10 path through 3.
# grid_camera_sim reads the same grid and sensor keys: load this file into it too, so that the simulated
# world and the planner's model agree, as in the experiments. Every key is described in README (vs_planner).

# Search grid: cell side (m); a cell is an obstacle when more than this fraction of its map cells are occupied
# (the office floor's 0.15 m walls fill a tenth of a 1 m cell); occupied from this percent on.
cell_size: 1.0
obstacle_fraction: 0.1
occupied_threshold: 65

# Sensor (Eq. 3, in search cells): detection rate at distance 0, its spread, range, field of view (rad),
# P(present) behind an obstacle, false positives, and the spread of a detection's location (sigma + growth x range).
eta: 0.9
sigma: 4.247
range: 5.0
fov: 6.283185307179586
beta_block: 0.05
false_positive: 0.002
locate_sigma: 0.0
locate_growth: 0.1

# Method: proposed_extensions ("Proposed + extensions", a separate row of the team experiments: no second look
# from the robot's own cell while exploring, teammates' targets and surroundings down-weighted, belief peaks
# verified) or proposed (the paper's method only). On the office floor the paper's Proposed with the 7x7
# baseline's kernel stays at its cell: the kernel has little contrast, so Eq. 9b's discount makes the robot's
# own cell the only hot spot once its surroundings are seen (docs/models.md; measured: objsearch experiment
# office --trials 40, accuracy 0.075 at distance 8; from (28, 7) to the conference room the team simulator
# localises 0 of 20 targets with Proposed, 18 of 20 with the extensions).
method: proposed_extensions

# Policy and planning: baseline policy file (objsearch experiment office writes one; this one is
# config/baseline-7x7.json, seed 1), kernel side, hot-spot seeds, hot spots in the Eq. 10 path, Eq. 9b exponent,
# found threshold (belief in one cell), seed of the hill climbing.
kernel: 5
hot_spot_seeds: 60
max_hot_spots: 3
gamma: 1.0
found_threshold: 0.8
seed: 0

# Seconds to wait for a reading after arriving before planning anyway; 0 = no time limit on the search.
look_wait: 2.0
max_time: 0.0
