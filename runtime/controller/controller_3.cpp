#include "controller/controller_impl.hpp"

namespace helix::runtime {
template class Controller<3>;
}  // namespace helix::runtime
