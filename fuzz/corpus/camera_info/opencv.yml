%YAML:1.0
---
image_width: 1280
image_height: 720
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 9.1556072719327040e+02, 0., 6.4065317687466430e+02, 0.,
       9.1410197335938830e+02, 3.5859637765120913e+02, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 5
   cols: 1
   dt: d
   data: [ 9.7432771873558340e-02, -1.9966617542221210e-01,
       -2.7862006592016430e-04, 6.5240931129403250e-04,
       4.2734313012286020e-02 ]
