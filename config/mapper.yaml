# Parameters of the mapper node (nodes/mapper), loaded into its private namespace by launch/mapper.launch.
frame: map                 # the fixed frame of the octree and the grids
resolution: 0.05           # voxel edge (m)
rate: 2.0                  # integration and publication rate (Hz): the newest cloud and scan each time
cloud_max_range: 4.0       # camera rays longer than this (m) only clear space
scan_max_range: 8.0        # laser rays longer than this (m) only clear space
z_min: 0.1                 # height band projected onto the 2D grid (m): above the floor ...
z_max: 2.0                 # ... up to the robot's height and the doors' tops
prob_hit: 0.7              # octomap's sensor model: occupancy probability of a hit,
prob_miss: 0.4             # of a miss,
clamping_min: 0.12         # the clamping limits (how fast a voxel can change again),
clamping_max: 0.97
occupancy_threshold: 0.5   # and the threshold from which a voxel is occupied
discretize: true           # one ray per end voxel (octomap's discretize option)
max_age: 2.0               # data stamped longer ago than this (s) is skipped as stale
tf_tolerance: 0.2          # how far (s) past tf's newest or before its oldest sample a stamp may lie
file: mapper.ot            # the tree's file (.ot: probabilities, .bt: maximum likelihood); relative to ROS_HOME
resume: false              # load the tree of `file` at start when it exists
save_on_shutdown: true
static_map_service: static_map   # nav_msgs/GetMap serving the static map the grid starts from ("" = none)
static_map_wait: 10.0      # how long (s) to wait for it
# Without a static map the grid spans this rectangle (m):
grid_origin_x: -10.0
grid_origin_y: -10.0
grid_width: 20.0
grid_height: 20.0
