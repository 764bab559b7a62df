# The cereal box of maps/kitchen.world.yaml (core/rgbdsim's `cereal_front` texture on its front face).
# front.png is written by `objsearch vision2d object-images models`.
name: cereal
class: cereal_box
image: front.png
# The front face is 19 x 27 cm; the box is 7 cm deep.
size_m: [0.19, 0.27, 0.07]
colour_hints:
  - {name: yellow, rgb: [240, 175, 30]}
  - {name: red, rgb: [200, 20, 30]}
  - {name: blue, rgb: [30, 70, 170]}
training:
  rotations: 12
  # At 0.6 to 1.6 m the face is 1.4 to 0.5 times the size of front.png.
  scales: [1.4, 1.0, 0.75, 0.56]
  keypoints_per_view: 120
