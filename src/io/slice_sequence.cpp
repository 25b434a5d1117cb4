// placeholder while being written
#include "io/slice_sequence.h"
