#include "npr/silhouette.h"
