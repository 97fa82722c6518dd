#include "controller/controller_impl.hpp"

namespace helix::runtime {
template class Controller<5>;
}  // namespace helix::runtime
