# The soda can of maps/kitchen.world.yaml (core/rgbdsim's `soda_label` texture around its side), seen from the
# front: front.png is the can's orthographic front view at 1500 px/m, written by
# `objsearch vision2d object-images models`.
name: coke
class: sodacan
image: front.png
# The silhouette is 6.6 cm wide and 12.2 cm high; the can's axis is one radius (3.3 cm) behind the front.
size_m: [0.066, 0.122, 0.066]
colour_hints:
  - {name: red, rgb: [200, 20, 30]}
  - {name: white, rgb: [250, 250, 245]}
training:
  rotations: 12
  # The can is small: at 1.6 m it is a quarter of front.png's size.
  scales: [1.0, 0.7, 0.5, 0.35, 0.25]
  keypoints_per_view: 120
