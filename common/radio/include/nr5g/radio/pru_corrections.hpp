// Per-gNB differential corrections from a positioning reference unit (PRU,
// 3GPP Rel-18; docs/radio.md, "The PRU"): the pru process's output and an
// input of ue_receiver. The DDS message nr5g/pru_corrections carries the
// same fields (radio_msg converts).
//
// correction_m of gNB g: what the PRU measured minus the range its surveyed
// position gives to the announced gNB position, with the PRU's own common
// clock removed, filtered over time (sync error + Tx TEG + what of the
// channel and the gNB's survey error it shares with a UE nearby). Relative:
// defined up to one term common to every gNB, which a TDoA receiver absorbs.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace nr5g::radio {

struct GnbCorrection {
  uint32_t gnb_id = 0;
  double correction_m = 0.0;  ///< subtract from the gNB's (pseudo-)range
  double sigma_m = 0.0;       ///< 1σ of the correction at stamp_ns
  int64_t stamp_ns = 0;       ///< the PRU epoch of its last update (scenario time)
  uint32_t epochs_used = 0;   ///< PRU epochs that updated it so far
};

struct PruCorrections {
  uint32_t pru_id = 0;
  int64_t stamp_ns = 0;  ///< the PRU epoch this set was published at
  Eigen::Vector3d p_surveyed = Eigen::Vector3d::Zero();
  std::vector<GnbCorrection> gnbs;
};

}  // namespace nr5g::radio
