// placeholder while being written
#include "io/metaimage.h"
