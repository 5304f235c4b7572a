# The camera section of ara's configuration: written by `ara config print camera --yaml` from the defaults in code
# (a test keeps them equal). Every key is optional; override any in a file given to a verb's --config.
camera:  # the simulated RGB-D camera (ASUS Xtion Pro Live)
  intrinsics:
    width: 640                            # [px]
    height: 480                           # [px]
    fx: 570.3                             # [px]
    fy: 570.3                             # [px]
    cx: 319.5                             # [px]
    cy: 239.5                             # [px]
  noise:
    enabled: true
    base: 0.0012                          # [m]
    quadratic: 0.0019                     # [1/m] sigma(z) = base + quadratic (z - reference)^2 (Nguyen, Izadi, Lovell 2012)
    reference: 0.4                        # [m]
  min_range: 0.4                          # [m] depth (optical z) below which pixels are invalid
  max_range: 3.5                          # [m] depth above which pixels are invalid
  dropout: 0                              # probability that a valid pixel is reported NaN, [0, 1)
