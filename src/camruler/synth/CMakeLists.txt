camruler_module(synth DEPS camruler::core camruler::media opencv_imgcodecs)
