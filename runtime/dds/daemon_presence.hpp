// Is another daemon already publishing on this participant's domain and topic prefix? helixd
// asks before it creates any writer of its own, so a daemon refused at start never shows
// itself to the running one (which would fault on seeing it: DdsControllerIo's watch).
// Set-up code: blocks up to the window.
#pragma once

#include <chrono>

#include "dds/dds_participant.hpp"
#include "loop/stop_flag.hpp"

namespace helix::dds {

// Writers of <prefix>/controller_status in other participants seen within `window` (it
// returns as soon as one is seen, or when stop is requested).
int other_daemons_within(DdsParticipant& participant, std::chrono::milliseconds window,
                         const runtime::StopFlag* stop = nullptr);

}  // namespace helix::dds
