#include "gbuffer/gbuffers.h"
