# object_detection_2d's detector (vision2d_cv::detect::DetectParams; a field left out keeps its default).
# launch/object_detection_2d.launch passes this file as ~config.
scene_keypoints: 600        # strongest FAST corners kept per frame
matching:
  ratio: 0.8                # Lowe's ratio test
  max_distance: 80          # largest Hamming distance of a match (of 256 bits)
  cross_check: true
  distinct_radius: 6.0      # px: copies of one object point from several training views do not reject each other
estimator: magsac           # findHomography: ransac or magsac (USAC_MAGSAC)
inlier_threshold: 2.0       # px
max_iterations: 2000
estimator_confidence: 0.995
refinements: 5              # least-squares re-estimation rounds on the inliers
min_inliers: 10
min_area: 300.0             # px², the located quadrilateral
max_colour_distance: 0.7    # Bhattacharyya distance between the model's and the region's hue x saturation
colour:                     # paper B's colour operator (ffi/vision2d-cv/src/colour.rs), tuned on render seeds 0..200
  back_projection_threshold: 0.15  # share of the model's largest hue x saturation bin
  closing: 9                # px, square closing kernel
  min_area: 450.0           # px², a blob (the can at 1.6 m is about 880)
  max_colour_distance: 0.6  # Bhattacharyya, the blob's colours against the model's
  min_aspect_agreement: 0.5 # the blob rectangle's aspect against the face's
  min_fill: 0.5             # share of its rectangle the blob fills
  max_tilt: 0.7             # rad, the rectangle's long side off the face's upright long side
colour_confidence: 0.6      # a blob alone: its score times this
