#include "controller/controller_impl.hpp"

namespace helix::runtime {
template class Controller<7>;
}  // namespace helix::runtime
