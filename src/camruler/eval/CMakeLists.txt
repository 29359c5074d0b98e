# eval: truth matching and error tallies of the evaluation commands, above the algorithms and the
# generator. Pure: true scenes and reports in, scores out; the readers of ground-truth files live
# in io, the printing in apps.
camruler_module(eval DEPS camruler::core camruler::synth camruler::measure camruler::stereo camruler::plane
                      camruler::track)
