camruler_module(stereo DEPS camruler::core camruler::synth camruler::detect opencv_calib3d opencv_imgproc opencv_videoio)
