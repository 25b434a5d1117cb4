#include "lines/hausdorff.h"
