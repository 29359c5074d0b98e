camruler_module(stereo DEPS camruler::core opencv_calib3d opencv_imgproc opencv_videoio)
