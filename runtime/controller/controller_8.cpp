#include "controller/controller_impl.hpp"

namespace helix::runtime {
template class Controller<8>;
}  // namespace helix::runtime
