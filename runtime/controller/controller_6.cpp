#include "controller/controller_impl.hpp"

namespace helix::runtime {
template class Controller<6>;
}  // namespace helix::runtime
