# The Zhao et al. head (configs/zhao2011/camera_head.yaml) with a camera calibration loaded from
# a file written by `saccade identify cameras --camera 1=DIR ... --camera 4=DIR --out calib.yaml`:
# each camera (matched by name, default its number) takes the calibrated intrinsics and distortion,
# cameras 2-4 are placed by the calibrated poses relative to camera 1. See docs/camera-calibration.md.
sensor:
  width_px: 512
  height_px: 512
  pixel_pitch: 10.0e-6        # not stated in the paper; IDP Express camera head, docs/optics.md
pinhole_distance: focal_length  # fx = f / pixel pitch (image_distance: fx = b / pixel pitch)
object_width_m: 0.007           # 6 x 6 x 7 mm flower, largest side (Zhao et al. IV)
switching_points: computed      # from eq. (1)-(6); the paper's: [0.215, 0.453, 0.732]
array_pitch_m: 0.023            # 23 mm, Zhao et al. III-A: camera 1 sits at its nominal place
calibration: calibration/example_head_calibration.yaml  # intrinsics, distortion, poses of cameras 2-4
mount:
  tilt_axis_offset_m: [0.0, 0.0, 0.0]  # not stated in the paper
  head_offset_m: [0.0, 0.0, 0.0]       # not stated in the paper
cameras:                        # numbered clockwise from the lower left, seen from behind
  - number: 1
    focal_length_m: 0.0035      # 3.5 mm
    f_number: 6
    focus_distance_m: 0.165     # 165 mm
  - number: 2
    focal_length_m: 0.006       # 6.0 mm
    f_number: 6
    focus_distance_m: 0.400     # 400 mm
  - number: 3
    focal_length_m: 0.012       # 12.0 mm (the paper's lens name VCL-03S12XM is a 3.5 mm lens)
    f_number: 6
    focus_distance_m: 0.630     # 630 mm
  - number: 4
    focal_length_m: 0.012       # 12.0 mm
    f_number: 6
    focus_distance_m: 0.870     # 870 mm
