# Work-plane (checkerboard) calibration and M-Calib object localization. Independent of synth:
# generated scenes are used only by tests/plane and the evaluation command.
camruler_module(plane DEPS camruler::core camruler::solid camruler::detect opencv_calib3d opencv_imgproc)
