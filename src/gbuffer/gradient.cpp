#include "gbuffer/gradient.h"
