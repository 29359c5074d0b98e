camruler_module(synth DEPS camruler::core camruler::solid camruler::media)
