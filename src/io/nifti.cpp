// placeholder while being written
#include "io/nifti.h"
