// fastddsgen's classes and TopicDataTypes (canyon.cxx, canyonPubSubTypes.cxx, generated into the
// build tree). fastddsgen 2.3 writes the module constant NUM_SYSTEMS unqualified at global scope in
// canyon.cxx (the array members sized by it), which does not compile; this using-declaration makes
// the generated files compile as they are.
#include "canyon.h"
using canyon::v1::NUM_SYSTEMS;
#include "canyon.cxx"
#include "canyonPubSubTypes.cxx"
