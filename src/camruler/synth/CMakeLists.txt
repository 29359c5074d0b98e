camruler_module(synth DEPS camruler::core camruler::media)
