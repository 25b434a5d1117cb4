#include "lines/bezier_fit.h"
