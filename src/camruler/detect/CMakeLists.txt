camruler_module(detect DEPS camruler::core opencv_dnn)
