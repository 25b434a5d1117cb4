#include "gbuffer/raycast.h"
