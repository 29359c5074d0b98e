# stereo: rig calibration, NCC matching, distance models and the StereoPipeline, which tracks the
# left objects between frames (camruler::track).
camruler_module(stereo DEPS camruler::core camruler::detect camruler::track opencv_calib3d opencv_imgproc)
