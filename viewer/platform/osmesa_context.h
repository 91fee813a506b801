// The OSMesa headless context; see headless_context.h.
#pragma once
#include "headless_context.h"
