#include "lines/canny.h"
