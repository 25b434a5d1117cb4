#include "light/light_map.h"
