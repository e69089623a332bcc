// What the server may not use: the engine's world, behind its public face.
#include "world/world.h"

int reaches_into_world() { return 0; }
