# The box of OpenCV's feature-matching samples (Debian's opencv-doc; the image is read from there, never copied).
name: box
class: box
image: /usr/share/doc/opencv-doc/examples/data/box.png
# Not measured: an assumed 12 x 9 cm face, 4 cm deep (only the photos use this model).
size_m: [0.12, 0.09, 0.04]
training:
  rotations: 16
  scales: [1.0, 0.75, 0.56, 0.42]
  keypoints_per_view: 300
