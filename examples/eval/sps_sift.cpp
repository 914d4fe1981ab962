// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 the reid developers
//
// reid_eval's SPS methods of SIFT and SIFT + colour: their pipelines, compiled here.

#include "sps_methods_impl.hpp"

// The one instantiation of the metric's fit (declared extern in sps_methods_impl.hpp).
template reid::Status reid::LearnedMetric::fit<double>(const Eigen::MatrixXf&, const std::vector<reid::IdentityId>&);

namespace reid_eval {
template std::optional<SpsRunner> make_sps_runner<reid::Sift>(const std::string&, bool);
template std::optional<SpsRunner> make_sps_runner<Fused>(const std::string&, bool);
}  // namespace reid_eval
