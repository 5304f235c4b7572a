# Simulated RGB-D camera: ASUS Xtion Pro Live depth stream (facts in shared DESIGN.md).
camera:
  intrinsics: {width: 640, height: 480, fx: 570.3, fy: 570.3, cx: 319.5, cy: 239.5}   # px
  # Axial noise sigma(z) = base + quadratic * (z - reference)^2 (Nguyen, Izadi, Lovell 2012), m.
  noise: {enabled: true, base: 0.0012, quadratic: 0.0019, reference: 0.4}
  min_range: 0.4    # m, optical depth below which pixels are NaN
  max_range: 3.5    # m, above which pixels are NaN
  dropout: 0.0      # probability that a valid pixel is reported NaN
