#include "controller/limit_enforcer.hpp"

namespace helix::runtime {

template class LimitEnforcer<6>;
template class LimitEnforcer<7>;

}  // namespace helix::runtime
