#include "controller/controller_impl.hpp"

namespace helix::runtime {
template class Controller<2>;
}  // namespace helix::runtime
