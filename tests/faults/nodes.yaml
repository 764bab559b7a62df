# The fault-injection table (tests/faults/check_faults.py reads it; tests/faults/faults.test runs it under rostest).
# A node joins the suite with an entry here, no code. For every input the suite sends the good message, then every
# malformed variant tests/faults/cases.py generates from the message definition (NaN/inf/tiny/huge floats, integer
# extremes, flipped bools, empty/unknown/huge strings and frames, zero/future/past stamps, empty/huge/longer/shorter
# arrays), then the good message again; the node must stay alive and answer the good message.
#
# Fields of an entry (strings may use {share}, the objsearch package folder, and {tmp}, a fresh folder per run):
#   node: executable of package objsearch        name: node name (default: node)
#   args: positional arguments                   params: private parameters (set as /NAME/KEY before start)
#   remap: {from: to}                            companions: entries (node/args/params) started before, stopped after
#   ready: {topic, type} or {service}: the node is up when it publishes or serves this (else 2 s after start)
#   state: {file, pattern}: a stateful node: its persistent state, a file; the suite compares the set of regex-group
#          tuples of `pattern` in it. A stateful node is SIGKILLed and restarted halfway through its first input,
#          and must have lost nothing.
#   result: {topic, type, expect, timeout}: a message that must arrive (matching expect) by the end of all inputs
#   inputs: list of
#     topic: NAME, type: pkg/Msg   or   service: NAME, type: pkg/Srv
#     good: the good message's fields (YAML; "$now" in a time field = now; the string "$unique" = a new name per
#           message sent); or good_from_topic: TOPIC (the first message on it); or good_from: module:function
#           (a Python function under tests/ or tests/faults/ returning the message)
#     before: [{topic, type, msg}] sent before each good message (to put the node in the state the good one needs)
#     after: [{topic, type, msg}] sent after each good message (a probe whose answer shows the good one was taken)
#     answer: topic inputs {topic, type, expect, timeout}: the good message is answered when a message on `topic`
#           arrives after it for which the Python expression `expect` over `m` (and `good`, the message sent) is
#           true; service inputs {expect}: over the response `r`
#     state: the exact set of tuples the node's state must hold after the input (the good evidence)
#     case_wait: seconds to wait for an answer after each malformed case (default 0.15)
#     quiet: after the cases, the suite waits until no answer came for this many seconds (default 1), so that the
#           node has worked off its queue before the good message: longer than the node takes for one message
#     meaning: module:function (a Python file of tests/faults/) returning (label, message, reason) cases that are
#           well-formed but wrong in meaning (e.g. clouds:malformed): after each the node must log a line matching
#           the regex `reason` (its reason for refusing it) and must not answer it; the table's row "TOPIC (meaning)"
#           counts the cases, those with the reason logged and those answered
#     meaning_wait: seconds to wait for that log line (default 10)
#
# Example, for a new node (rgbd_sim: takes base_pose_ground_truth, answers on detections):
#   - node: rgbd_sim
#     args: ["{share}/maps/kitchen.pl"]
#     inputs:
#       - topic: base_pose_ground_truth
#         type: nav_msgs/Odometry
#         good: {header: {frame_id: map, stamp: $now}, pose: {pose: {position: {x: 2.0, y: 1.6}, orientation: {w: 1}}}}
#         answer: {topic: detections, type: objsearch_msgs/DetectionArray}
# Every node executable of the package (build/ws/lib/objsearch) has an entry, or is listed in `without_inputs` with
# the reason: the suite fails on a node in neither.
without_inputs:
  detection_replay: it takes no topic or service (only its script file, checked by its own tests)
nodes:
  - node: semantic_map
    args: ["{share}/maps/kitchen.pl"]
    params: {kb: "{tmp}/semantic_map_kb.pl"}
    ready: {topic: object_beliefs, type: objsearch_msgs/BeliefArray}
    state:
      file: "{tmp}/semantic_map_kb.pl"
      pattern: 'evidence\(seen\((\w+),(\w+),-?\d+,-?\d+\),(true|false)\)\.'
    inputs:
      - topic: detections
        type: objsearch_msgs/DetectionArray
        good:
          header: {frame_id: base_link, stamp: $now}
          sensor_pose_map: {position: {x: 2.0, y: 1.6}, orientation: {z: 0.7071068, w: 0.7071068}}
          has_sensor_pose_map: true
          searched: [coke, cereal]
          detections:
            - object_class: sodacan
              instance_id: coke
              confidence: 0.9
              pose_sensor: {position: {x: 0.9, y: 0.0, z: 0.3}, orientation: {w: 1.0}}
              pose_map: {position: {x: 2.0, y: 2.5, z: 0.8}, orientation: {w: 1.0}}
              has_pose_map: true
              range: 0.95
              bearing: 0.0
              detector: faults
        answer: {topic: object_beliefs, type: objsearch_msgs/BeliefArray}
        state: [[coke, table_1_south, "true"], [cereal, table_1_south, "false"]]
      - service: get_room_prior
        type: objsearch_msgs/GetRoomPrior
        good: {room: kitchen, objects: [coke], time: 0}
        answer:
          expect: "r.success and len(r.beliefs) == 1 and abs(sum(r.beliefs[0].probabilities) + r.beliefs[0].p_none - 1) < 1e-6"

  - node: map_server
    args: ["{share}/maps/kitchen.yaml"]
    ready: {service: static_map}
    inputs:
      - service: static_map
        type: nav_msgs/GetMap
        answer: {expect: "r.map.info.width > 0 and len(r.map.data) == r.map.info.width * r.map.info.height"}

  - node: base_sim
    params: {x: 1.05, y: 0.5, yaw: 1.5708}
    companions:
      - {node: map_server, args: ["{share}/maps/kitchen.yaml"], ready: {service: static_map}}
    ready: {topic: move_base/status, type: actionlib_msgs/GoalStatusArray}
    inputs:
      - topic: move_base/goal
        type: move_base_msgs/MoveBaseActionGoal
        good:
          header: {stamp: $now}
          goal_id: {id: $unique, stamp: $now}
          goal:
            target_pose:
              header: {frame_id: map, stamp: $now}
              pose: {position: {x: 1.05, y: 0.9}, orientation: {z: 0.7071068, w: 0.7071068}}
        answer:
          topic: move_base/result
          type: move_base_msgs/MoveBaseActionResult
          expect: "m.status.goal_id.id == good.goal_id.id and m.status.status == 3"
          timeout: 20
      - topic: move_base/cancel
        type: actionlib_msgs/GoalID
        good: {id: "", stamp: 0}
        before:
          - topic: move_base/goal
            type: move_base_msgs/MoveBaseActionGoal
            msg:
              goal_id: {id: $unique, stamp: $now}
              goal: {target_pose: {header: {frame_id: map}, pose: {position: {x: 5.5, y: 1.8}, orientation: {w: 1.0}}}}
        answer:
          topic: move_base/result
          type: move_base_msgs/MoveBaseActionResult
          expect: "m.status.status == 2"
      - topic: move_base_simple/goal
        type: geometry_msgs/PoseStamped
        good:
          header: {frame_id: map, stamp: $now}
          pose: {position: {x: 1.05, y: 0.6}, orientation: {z: 0.7071068, w: 0.7071068}}
        answer:
          topic: move_base/result
          type: move_base_msgs/MoveBaseActionResult
          expect: "m.status.status == 3"
          timeout: 30
      - topic: map
        type: nav_msgs/OccupancyGrid
        good_from_topic: map
        answer:
          topic: move_base/result
          type: move_base_msgs/MoveBaseActionResult
          expect: "m.status.status == 3"
          timeout: 30
        after:
          - topic: move_base_simple/goal
            type: geometry_msgs/PoseStamped
            msg: {header: {frame_id: map}, pose: {position: {x: 1.05, y: 0.5}, orientation: {z: 0.7071068, w: 0.7071068}}}

  - node: goal_dispatch
    companions:
      - {node: map_server, args: ["{share}/maps/kitchen.yaml"], ready: {service: static_map}}
      - {node: base_sim, params: {x: 1.05, y: 0.5, yaw: 1.5708}, ready: {topic: move_base/status, type: actionlib_msgs/GoalStatusArray}}
    inputs:
      - topic: goal_dispatch/goal
        type: geometry_msgs/PoseStamped
        good:
          header: {frame_id: map, stamp: $now}
          pose: {position: {x: 1.05, y: 0.9}, orientation: {z: 0.7071068, w: 0.7071068}}
        answer:
          topic: goal_dispatch/report
          type: objsearch_msgs/GoalReport
          expect: "m.outcome == m.ARRIVED and abs(m.goal.pose.position.y - 0.9) < 1e-6"
          timeout: 20
      - topic: goal_dispatch/cancel
        type: actionlib_msgs/GoalID
        good: {id: "", stamp: 0}
        before:
          - topic: goal_dispatch/goal
            type: geometry_msgs/PoseStamped
            msg: {header: {frame_id: map}, pose: {position: {x: 5.5, y: 1.8}, orientation: {w: 1.0}}}
        answer:
          topic: goal_dispatch/report
          type: objsearch_msgs/GoalReport
          expect: "m.outcome == m.CANCELLED"
      - topic: move_base/result
        type: move_base_msgs/MoveBaseActionResult
        good:
          header: {stamp: $now}
          status: {goal_id: {id: $unique, stamp: $now}, status: 3, text: "a result for a goal the node never sent"}
        case_wait: 0.02
      - topic: move_base/status
        type: actionlib_msgs/GoalStatusArray
        good:
          header: {stamp: $now}
          status_list: [{goal_id: {id: $unique, stamp: $now}, status: 1}]
        case_wait: 0.02
      - topic: move_base/feedback
        type: move_base_msgs/MoveBaseActionFeedback
        good:
          header: {stamp: $now}
          status: {goal_id: {id: $unique, stamp: $now}, status: 1}
          feedback: {base_position: {header: {frame_id: map, stamp: $now}, pose: {position: {x: 1.05, y: 0.6}, orientation: {w: 1.0}}}}
        case_wait: 0.02

  - node: camera_sim
    args: ["{share}/maps/kitchen.pl"]
    params: {truth: "cereal:table_1 coke:table_2", seed: 1}
    inputs:
      - topic: base_pose_ground_truth
        type: nav_msgs/Odometry
        good:
          header: {frame_id: map, stamp: $now}
          child_frame_id: base_link
          pose: {pose: {position: {x: 2.0, y: 1.6}, orientation: {z: 0.7071068, w: 0.7071068}}}
        before:
          - topic: base_pose_ground_truth
            type: nav_msgs/Odometry
            msg: {header: {frame_id: map}, child_frame_id: base_link, pose: {pose: {position: {x: 1.05, y: 0.5}, orientation: {w: 1.0}}}}
        before_wait: 0.5
        case_wait: 0.3
        answer:
          topic: detections
          type: objsearch_msgs/DetectionArray
          expect: "m.has_sensor_pose_map and m.header.frame_id == 'base_link' and all(d.object_class for d in m.detections)"

  - node: grid_camera_sim
    params: {targets: "coke:28.5,7.0", seed: 1, look_period: 0.5}
    companions:
      - {node: map_server, args: ["{share}/maps/office_floor.yaml"], ready: {service: static_map}}
    inputs:
      - topic: base_pose_ground_truth
        type: nav_msgs/Odometry
        good:
          header: {frame_id: map, stamp: $now}
          child_frame_id: base_link
          pose: {pose: {position: {x: 28.0, y: 7.0}, orientation: {w: 1.0}}}
        case_wait: 0.05
        answer:
          topic: detections
          type: objsearch_msgs/DetectionArray
          expect: "m.searched == ['coke'] and m.has_sensor_pose_map and abs(m.sensor_pose_map.position.x - 28.0) < 1e-6"
      - topic: map
        type: nav_msgs/OccupancyGrid
        good_from_topic: map
        case_wait: 0.05
        answer:
          topic: detections
          type: objsearch_msgs/DetectionArray
          expect: "m.searched == ['coke']"

  - node: belief_markers
    inputs:
      - topic: beliefs
        type: objsearch_msgs/BeliefArray
        good:
          header: {frame_id: map, stamp: $now}
          source: faults
          beliefs:
            - object: coke
              object_class: sodacan
              room: kitchen
              locations: [table_1, table_2]
              positions: [{x: 2.0, y: 2.5}, {x: 4.5, y: 1.8}]
              probabilities: [0.5, 0.3]
              p_none: 0.2
        answer:
          topic: markers
          type: visualization_msgs/MarkerArray
          expect: "len(m.markers) > 2"

  - node: object_recognition_3d
    params: {model: "{share}/tests/../ffi/pcl-sys/tests/data/milk.pcd", instance_id: milk_1}
    inputs:
      - topic: points
        type: sensor_msgs/PointCloud2
        good_from: check_object_recognition_3d:milk_cloud
        meaning: clouds:malformed
        case_wait: 0.5
        quiet: 5
        answer:
          topic: detections
          type: objsearch_msgs/DetectionArray
          expect: "len(m.detections) == 1 and m.detections[0].instance_id == 'milk_1'"
          timeout: 30

  - node: object_detection_2d
    params: {models: "{share}/models/cereal {share}/models/coke"}
    inputs:
      - topic: camera/rgb/image_raw
        type: sensor_msgs/Image
        good_from: check_object_detection_2d:frame
        before:
          - topic: camera/rgb/camera_info
            type: sensor_msgs/CameraInfo
            msg: {header: {frame_id: camera_rgb_optical_frame}, width: 160, height: 120, K: [150, 0, 79.5, 0, 150, 59.5, 0, 0, 1]}
        answer:
          topic: detections
          type: objsearch_msgs/DetectionArray
          expect: "sorted(m.searched) == ['cereal', 'coke'] and len(m.detections) == 0"
          timeout: 30
      - topic: camera/rgb/camera_info
        type: sensor_msgs/CameraInfo
        good: {header: {frame_id: camera_rgb_optical_frame, stamp: $now}, width: 160, height: 120, K: [150, 0, 79.5, 0, 150, 59.5, 0, 0, 1]}
        case_wait: 0.02
      - topic: camera/depth/image_raw
        type: sensor_msgs/Image
        good: {header: {frame_id: camera_depth_optical_frame, stamp: $now}, width: 2, height: 2, encoding: 32FC1, step: 8,
               data: [0, 0, 128, 63, 0, 0, 128, 63, 0, 0, 128, 63, 0, 0, 128, 63]}
        case_wait: 0.02
      - topic: /tf
        type: tf2_msgs/TFMessage
        good:
          transforms:
            - header: {frame_id: map, stamp: $now}
              child_frame_id: camera_rgb_optical_frame
              transform: {translation: {x: 0.1, z: 0.5}, rotation: {w: 1.0}}
        case_wait: 0.02
      - topic: /tf_static
        type: tf2_msgs/TFMessage
        good:
          transforms:
            - header: {frame_id: base_link, stamp: $now}
              child_frame_id: camera_depth_optical_frame
              transform: {translation: {x: 0.1, z: 0.5}, rotation: {w: 1.0}}
        case_wait: 0.02

  - node: room_planner
    args: ["{share}/maps/kitchen.pl"]
    params: {room: kitchen, kb: "{tmp}/planner_kb.pl"}
    companions:
      - {node: map_server, args: ["{share}/maps/kitchen.yaml"], ready: {service: static_map}}
      - {node: base_sim, params: {x: 1.05, y: 0.5, yaw: 1.5708}, ready: {topic: move_base/status, type: actionlib_msgs/GoalStatusArray}}
      - {node: semantic_map, args: ["{share}/maps/kitchen.pl"], params: {kb: "{tmp}/planner_kb.pl"}, ready: {topic: object_beliefs, type: objsearch_msgs/BeliefArray}}
      - {node: camera_sim, args: ["{share}/maps/kitchen.pl"], params: {truth: "cereal:table_1 coke:table_2", seed: 1}}
    result:
      topic: planner_beliefs
      type: objsearch_msgs/BeliefArray
      expect: "sorted((b.object, b.committed) for b in m.beliefs) == [('cereal', 'table_1'), ('coke', 'table_2')]"
      timeout: 200
    inputs:
      - topic: move_base/result
        type: move_base_msgs/MoveBaseActionResult
        good:
          header: {stamp: $now}
          status: {goal_id: {id: $unique, stamp: $now}, status: 3, text: "a result for a goal the planner never sent"}
      - topic: move_base/status
        type: actionlib_msgs/GoalStatusArray
        good:
          header: {stamp: $now}
          status_list: [{goal_id: {id: $unique, stamp: $now}, status: 1}]
      - topic: move_base/feedback
        type: move_base_msgs/MoveBaseActionFeedback
        good:
          header: {stamp: $now}
          status: {goal_id: {id: $unique, stamp: $now}, status: 1}
          feedback: {base_position: {header: {frame_id: map, stamp: $now}, pose: {position: {x: 1.05, y: 0.6}, orientation: {w: 1.0}}}}
        case_wait: 0.02
      - topic: detections
        type: objsearch_msgs/DetectionArray
        good:
          header: {frame_id: base_link, stamp: $now}
          sensor_pose_map: {position: {x: 1.05, y: 0.5}, orientation: {w: 1.0}}
          has_sensor_pose_map: true
          searched: [coke, cereal]

  - node: rgbd_sim
    args: ["{share}/maps/kitchen.world.yaml"]
    params: {rate: 10, seed: 1}
    companions:
      - {node: map_server, args: ["{share}/maps/kitchen.yaml"], ready: {service: static_map}}
    ready: {service: set_door}
    inputs:
      - topic: base_pose_ground_truth
        type: nav_msgs/Odometry
        good:
          header: {frame_id: map, stamp: $now}
          child_frame_id: base_link
          pose: {pose: {position: {x: 2.0, y: 1.6}, orientation: {z: 0.7071068, w: 0.7071068}}}
        case_wait: 0.2
        answer:
          topic: camera/depth/image_raw
          type: sensor_msgs/Image
          expect: "m.width == 640 and m.height == 480 and m.encoding == '32FC1' and len(m.data) == m.step * m.height"
      - service: set_door
        type: objsearch_msgs/SetDoor
        good: {door: entrance_door, open: true}
        answer: {expect: "r.success"}
      - service: move_object
        type: objsearch_msgs/MoveObject
        good: {object: coke, furniture: table_1, dx: 0.0, dy: 0.0, yaw: 0.0}
        answer: {expect: "r.success"}
      - topic: map
        type: nav_msgs/OccupancyGrid
        good_from_topic: map
        answer:
          topic: scan
          type: sensor_msgs/LaserScan
          expect: "len(m.ranges) > 0"

  - node: vs_planner
    params: {baseline: "{share}/config/baseline-7x7.json", targets: coke, robot_id: robot1}
    companions:
      - {node: map_server, args: ["{share}/maps/office_floor.yaml"], ready: {service: static_map}}
      - {node: base_sim, params: {x: 28.0, y: 7.0}}
    ready: {topic: belief_map/coke, type: nav_msgs/OccupancyGrid}
    inputs:
      - topic: detections
        type: objsearch_msgs/DetectionArray
        good:
          header: {frame_id: base_link, stamp: $now}
          sensor_pose_map: {position: {x: 28.0, y: 7.0}, orientation: {w: 1.0}}
          has_sensor_pose_map: true
          searched: [coke]
          detections: []
        answer:
          topic: team_belief
          type: objsearch_msgs/TeamBelief
          expect: "m.robot_id == 'robot1' and len(m.beliefs) == 48 * 15"
      - topic: map
        type: nav_msgs/OccupancyGrid
        good_from_topic: map
        answer: {topic: belief_map/coke, type: nav_msgs/OccupancyGrid, expect: "len(m.data) == 48 * 15"}
      - topic: base_pose_ground_truth
        type: nav_msgs/Odometry
        good:
          header: {frame_id: map, stamp: $now}
          child_frame_id: base_link
          pose: {pose: {position: {x: 28.0, y: 7.0}, orientation: {w: 1.0}}}
        case_wait: 0.02
      - topic: teammate_beliefs
        type: objsearch_msgs/TeamBelief
        good_from: teams:teammate_belief
        case_wait: 0.02
      - topic: move_base/result
        type: move_base_msgs/MoveBaseActionResult
        good:
          header: {stamp: $now}
          status: {goal_id: {id: $unique, stamp: $now}, status: 3, text: "a result for a goal the node never sent"}
        case_wait: 0.02
      - topic: move_base/status
        type: actionlib_msgs/GoalStatusArray
        good:
          header: {stamp: $now}
          status_list: [{goal_id: {id: $unique, stamp: $now}, status: 1}]
        case_wait: 0.02
      - topic: move_base/feedback
        type: move_base_msgs/MoveBaseActionFeedback
        good:
          header: {stamp: $now}
          status: {goal_id: {id: $unique, stamp: $now}, status: 1}
          feedback: {base_position: {header: {frame_id: map, stamp: $now}, pose: {position: {x: 1.05, y: 0.6}, orientation: {w: 1.0}}}}
        case_wait: 0.02

  - node: team_relay
    params: {robots: "robot1 robot2", csr: 1.0, seed: 1}
    inputs:
      - topic: /robot1/team_belief
        type: objsearch_msgs/TeamBelief
        good: {header: {frame_id: map, stamp: $now}, robot_id: robot1, sequence: 1}
        answer:
          topic: /robot2/teammate_beliefs
          type: objsearch_msgs/TeamBelief
          expect: "m.robot_id == 'robot1'"
      - topic: /robot2/team_belief
        type: objsearch_msgs/TeamBelief
        good: {header: {frame_id: map, stamp: $now}, robot_id: robot2, sequence: 1}
        answer:
          topic: /robot1/teammate_beliefs
          type: objsearch_msgs/TeamBelief
          expect: "m.robot_id == 'robot2'"

  - node: mapper
    params: {static_map_service: "", file: "{tmp}/mapper.ot", grid_origin_x: -2.0, grid_origin_y: -2.0, grid_width: 4.0, grid_height: 4.0}
    ready: {topic: revised_map, type: nav_msgs/OccupancyGrid}
    inputs:
      - topic: camera/depth_registered/points
        type: sensor_msgs/PointCloud2
        good_from: check_mapper_faults:wall_cloud
        case_wait: 0.6
        answer:
          topic: projected_map
          type: nav_msgs/OccupancyGrid
          expect: "100 in m.data"
      - topic: scan
        type: sensor_msgs/LaserScan
        good:
          header: {frame_id: map}
          angle_min: -0.5
          angle_max: 0.5
          angle_increment: 0.1
          range_min: 0.1
          range_max: 5.0
          ranges: [1.5, 1.5, 1.5, 1.5, 1.5, 1.5, 1.5, 1.5, 1.5, 1.5, 1.5]
        case_wait: 0.6
        answer:
          topic: projected_map
          type: nav_msgs/OccupancyGrid
          expect: "len(m.data) == 80 * 80"
      - service: save_octomap
        type: objsearch_msgs/SaveOctomap
        good: {path: "{tmp}/saved.bt"}
        answer: {expect: "r.success"}
      - topic: /tf
        type: tf2_msgs/TFMessage
        good:
          transforms:
            - header: {frame_id: map, stamp: $now}
              child_frame_id: camera_depth_optical_frame
              transform: {translation: {x: 0.1, z: 0.5}, rotation: {w: 1.0}}
        case_wait: 0.02
      - topic: /tf_static
        type: tf2_msgs/TFMessage
        good:
          transforms:
            - header: {frame_id: base_link, stamp: $now}
              child_frame_id: camera_link
              transform: {translation: {x: 0.1, z: 0.5}, rotation: {w: 1.0}}
        case_wait: 0.02

  # Issue #15: the loop mode's tf problems (tests/sensor_faults.py): the good cloud is from the recorded drive
  # (tests/data/kitchen_sensors.bag, at table_1_south), tf as rgbd_sim and base_sim give it.
  - node: object_recognition_3d
    name: object_recognition_3d_loop
    params: {models: "{share}/models3d/kitchen.json", tf_tolerance: 30}
    inputs:
      - topic: points
        type: sensor_msgs/PointCloud2
        good_from: sensor_faults:table_cloud
        before:
          - topic: /tf_static
            type: tf2_msgs/TFMessage
            msg:
              transforms:
                - {header: {frame_id: base_link, stamp: $now}, child_frame_id: camera_link,
                   transform: {translation: {x: 0.1, z: 1.2}, rotation: {y: 0.2231058, w: 0.9747941}}}
                - {header: {frame_id: camera_link, stamp: $now}, child_frame_id: camera_rgb_optical_frame,
                   transform: {rotation: {x: -0.5, y: 0.5, z: -0.5, w: 0.5}}}
          - topic: /tf
            type: tf2_msgs/TFMessage
            msg:
              transforms:
                - {header: {frame_id: map, stamp: $now}, child_frame_id: base_link,
                   transform: {translation: {x: 2.0, y: 1.6}, rotation: {z: 0.7071068, w: 0.7071068}}}
        meaning: sensor_faults:tf_problems
        case_wait: 0.2
        quiet: 3
        answer:
          topic: detections
          type: objsearch_msgs/DetectionArray
          expect: "m.has_sensor_pose_map and sorted(m.searched) == ['cereal', 'coke'] and abs(m.sensor_pose_map.position.y - 1.7) < 0.01"
          timeout: 30
      - topic: /tf
        type: tf2_msgs/TFMessage
        good:
          transforms:
            - header: {frame_id: map, stamp: $now}
              child_frame_id: base_link
              transform: {translation: {x: 2.0, y: 1.6}, rotation: {z: 0.7071068, w: 0.7071068}}
        case_wait: 0.02
      - topic: /tf_static
        type: tf2_msgs/TFMessage
        good:
          transforms:
            - header: {frame_id: base_link, stamp: $now}
              child_frame_id: camera_link
              transform: {translation: {x: 0.1, z: 1.2}, rotation: {y: 0.2231058, w: 0.9747941}}
        case_wait: 0.02

  # Issue #15: camera_info whose intrinsics cannot be used (tests/sensor_faults.py): refused with the reason.
  - node: object_detection_2d
    name: object_detection_2d_camera_info
    params: {models: "{share}/models/cereal {share}/models/coke"}
    inputs:
      - topic: camera/rgb/camera_info
        type: sensor_msgs/CameraInfo
        good: {header: {frame_id: camera_rgb_optical_frame, stamp: $now}, width: 160, height: 120, K: [150, 0, 79.5, 0, 150, 59.5, 0, 0, 1]}
        meaning: sensor_faults:camera_info_problems
