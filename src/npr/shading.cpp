#include "npr/shading.h"
