#include "ara/hal/hal.hpp"

namespace ara::hal {

const char* to_string(Foot foot) { return foot == Foot::a ? "foot_a" : "foot_b"; }

}  // namespace ara::hal
