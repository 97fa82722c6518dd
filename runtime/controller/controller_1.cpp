#include "controller/controller_impl.hpp"

namespace helix::runtime {
template class Controller<1>;
}  // namespace helix::runtime
