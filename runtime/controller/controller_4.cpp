#include "controller/controller_impl.hpp"

namespace helix::runtime {
template class Controller<4>;
}  // namespace helix::runtime
