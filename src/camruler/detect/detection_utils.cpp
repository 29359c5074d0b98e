// Placeholder translation unit so that camruler_detect is a library before its first algorithm.
#include "camruler/detect/detector.h"
