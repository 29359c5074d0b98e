camruler_module(synth DEPS camruler::core opencv_imgcodecs)
