# The inspection section of ara's configuration: written by `ara config print inspection --yaml` from the defaults in code
# (a test keeps them equal). Every key is optional; override any in a file given to a verb's --config.
inspection:  # the CNN's training
  train:  # training the encoder-decoder CNN
    epochs: 40                            # passes over the training images
    learning_rate: 0.0001                 # Adam, as the paper
    batch: 8                              # crops per step
    net:  # ignored when resuming (the checkpoint's network is used)
      widths: [8, 16, 32, 32, 32]         # output channels of encoders 1..5; decoder k mirrors encoder 5-k
      kernel: 7                           # convolution size of encoders and decoders (odd), paper: 7
      skips: true                         # decoder k also sees encoder 6-k's features at its scale (concatenated); the paper's text has none: without them IoU stays far below 0.8 (docs/inspection.md)
    seed: 1                               # weights, split, shuffling and augmentation
    validation_fraction: 0.15             # share of the images held out for the per-epoch IoU (at least 1)
    augment:
      crop_width: 160                     # [px] a random crop of this size (the whole image when it is smaller)
      crop_height: 128                    # [px]
      flips: true                         # horizontal and vertical, each with probability 1/2
      gain: 0.3                           # brightness gain drawn from [1 - gain, 1 + gain]
      channel_gain: 0.08                  # independent per-channel gain (white balance) in [1 -, 1 +]
      gamma: 0.25                         # gamma drawn from [1 - gamma, 1 + gamma]
      noise: 4                            # sigma of additive Gaussian noise, grey levels
