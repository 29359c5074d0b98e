camruler_module(measure DEPS camruler::core camruler::solid)
