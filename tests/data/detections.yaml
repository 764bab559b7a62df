# Two scripted readings of a camera at the kitchen's table_1_south waypoint: nothing, then the coke can.
frame_id: camera_rgb_optical_frame
arrays:
  - searched: [coke, cereal]
    sensor_pose_map: [2.0, 1.6, 1.5708]
  - searched: [coke, cereal]
    sensor_pose_map: [2.0, 1.6, 1.5708]
    detections:
      - {object_class: sodacan, instance_id: coke, confidence: 0.87, detector: sim,
         position_sensor: [0.1, -0.05, 0.9], position_map: [2.1, 2.5, 0.78], range: 0.91, bearing: -0.11,
         roi: [352, 210, 36, 64]}
