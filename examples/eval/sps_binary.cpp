// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
//
// reid_eval's SPS methods of the binary descriptors (BRIEF, ORB, FREAK) and ORB + colour: their pipelines, compiled
// here.

#include "sps_methods_impl.hpp"

namespace reid_eval {
template std::optional<SpsRunner> make_sps_runner<Brief>(const std::string&, bool);
template std::optional<SpsRunner> make_sps_runner<reid::Orb>(const std::string&, bool);
template std::optional<SpsRunner> make_sps_runner<reid::Freak>(const std::string&, bool);
template std::optional<SpsRunner> make_sps_runner<FusedOrb>(const std::string&, bool);
}  // namespace reid_eval
