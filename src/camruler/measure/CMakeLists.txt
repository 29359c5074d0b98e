# measure: sheet finding, object segmentation and the measurement pipeline; detector boxes come in
# through the detect layer's Detector interface (--model).
camruler_module(measure DEPS camruler::core camruler::solid camruler::detect)
